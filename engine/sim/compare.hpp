#pragma once
// The study's comparison (4.2): EP, ESP tracking and the non-modal baseline on the same target mode.
#include <string>
#include <vector>

#include "engine/sim/simulate.hpp"

namespace nnm {

enum class FrictionLevel { baseline, doubled };       // D_m = 1, D_l = 0.1 or 2 and 0.2 N m s/rad (study 4.21-4.22)

struct ComparisonRequest {
  Eigen::VectorXd sigma_rad;
  Eigen::VectorXd q_eq_rad;
  ModeTarget target;
  FrictionLevel friction = FrictionLevel::baseline;
  double duration_s = 10.0;
  double sample_rate_Hz = 1000.0;
  MetricWindows metric_windows;
};

struct ComparisonRow {
  std::string controller;                             // "energy_pumping", "esp_tracking", "non_modal"
  SimulationMetrics metrics;
  StopReason stop_reason = StopReason::completed;
  double wall_time_s = 0.0;
};

struct ComparisonResult {
  SimulationSetup setup;
  FrictionLevel friction = FrictionLevel::baseline;
  std::vector<ComparisonRow> rows;
  double wall_time_s = 0.0;
};

// Each controller starts at rest at q+ of the target (the ESP reference's phase 0) with the given friction.
ComparisonResult compare(const Robot& robot, const ComparisonRequest& request, const SimulationCallbacks& callbacks);

const char* friction_level_name(FrictionLevel level);

}  // namespace nnm
