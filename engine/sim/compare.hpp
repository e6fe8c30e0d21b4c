#pragma once
// The study's comparison (4.2): EP, ESP tracking and the non-modal baseline on the same target mode, and the hybrid
// of its 5.2 (ESP with energy-regulating damping).
#include <string>
#include <vector>

#include "engine/sim/simulate.hpp"

namespace nnm {

// The model file's friction (the study's D_m = 1, D_l = 0.1 N m s/rad for the David-like arm) or twice it (4.21-4.22).
enum class FrictionLevel { baseline, doubled };

struct ComparisonRequest {
  SetupRequest setup;                                 // sigma and the equilibrium (q_eq or theta_0)
  ModeTarget target;
  FrictionLevel friction = FrictionLevel::baseline;
  EspReferenceKind esp_reference = EspReferenceKind::fourier;   // ESP tracking's reference
  double esp_reference_step_s = 1e-3;                           // h of the seamed one
  double duration_s = 10.0;
  double sample_rate_Hz = 1000.0;
  MetricWindows metric_windows;
};

struct ComparisonRow {
  std::string controller;                             // "energy_pumping", "esp_tracking", "non_modal", "esp_damping_regulation"
  SimulationMetrics metrics;
  SimulationStopReason stop_reason = SimulationStopReason::completed;
  double wall_time_s = 0.0;
};

struct ComparisonResult {
  SimulationSetup setup;
  FrictionLevel friction = FrictionLevel::baseline;
  EspReferenceKind esp_reference = EspReferenceKind::fourier;
  MetricWindows metric_windows;                       // as used: comparison_windows(request)
  std::vector<ComparisonRow> rows;
  double wall_time_s = 0.0;
};

// The shortest power window after the settle time: two periods of the David-like arm's slowest mode (0.42 s).
inline constexpr double kMinComparisonWindowS = 1.0;

// check_comparison_request, and a duration that leaves kMinComparisonWindowS after the settle time and the power
// window's start (InputError naming "duration").
void check_comparison(const Robot& robot, const ComparisonRequest& request);

// The metric windows the runs use: the power window ends at the duration when that comes first.
MetricWindows comparison_windows(const ComparisonRequest& request);

// Each controller starts at rest at q+ of the target (the ESP reference's phase 0) with the given friction.
ComparisonResult compare(const Robot& robot, const ComparisonRequest& request, const SimulationCallbacks& callbacks);

const char* friction_level_name(FrictionLevel level);

}  // namespace nnm
