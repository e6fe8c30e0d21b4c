#pragma once
// The study's open trade-off of impacts (its 4.3 and 5.2): one scenario run with a horizontal plate at each of a row
// of heights along the mode, measuring the energy lost per hit, the peak contact force and whether the controller
// keeps the mode.
#include <vector>

#include "engine/sim/simulate.hpp"

namespace nnm {

// Where the plate's heights are measured from: the base frame's origin (z*), or the palm's lowest point on the target
// orbit, known once the mode is; or none given: a count of heights across the part of the swing a plate can take, from
// kSwingBelowLowest_m below that lowest point to just below the palm's start (a plate above it would hold the palm at
// t = 0; kSwingStartMargin of the row's span below it), which suits every setup and start (the page's default).
enum class PlateHeightOrigin { base_frame, lowest_palm_point, across_swing };

inline constexpr double kSwingBelowLowest_m = 0.005;  // a height without hits: the row's reference
inline constexpr double kSwingStartMargin = 0.05;

struct PlateSweepRequest {
  SimulationRequest scenario;                         // its impacts (law and parameters) at each height; a target
  std::vector<double> plate_heights_m;                // of the horizontal plate, along the base frame's z, from `origin`
  PlateHeightOrigin origin = PlateHeightOrigin::base_frame;
  int swing_height_count = 0;                         // across_swing: the number of heights (plate_heights_m unused)
};

// The request field of the heights: "heights" (base frame), "heights_above_lowest" or "heights_across_swing".
const char* plate_heights_field(PlateHeightOrigin origin);

// keeps_mode: the run completed, ended with at least half of E_d and stayed within kKeepsModeDistance_rad of the
// mode (distance_to_mode, steady state).
inline constexpr double kKeepsModeDistance_rad = 0.02;  // the study's ESP tracking error

struct PlateSweepPoint {
  double plate_height_m = 0.0;
  double above_lowest_m = 0.0;                        // z* above the palm's lowest point on the target orbit
  int hits = 0;                                       // contacts begun and ended in the steady state (t >= settle_time)
  double energy_lost_per_hit_J = 0.0;                 // mean of the plate's dissipation per contact; NaN without hits
  double peak_force_N = 0.0;                          // largest contact force of those hits (0 without hits)
  double distance_to_mode_rad = 0.0;
  double final_energy_J = 0.0;
  bool keeps_mode = false;
  SimulationStopReason stop_reason = SimulationStopReason::completed;
};

struct PlateSweepResult {
  SimulationSetup setup;
  double lowest_palm_z_m = 0.0;                       // of the target orbit, without a plate
  std::vector<PlateSweepPoint> points;                // in the order of the heights
  bool cancelled = false;
};

// Everything check_simulation_request checks, at every height, and the sweep's own needs: InputError naming "impacts"
// for an oriented plate (the sweep moves a horizontal one), "duration" not beyond the settle time (no hit would
// count), "controller.target" without a target, "heights" for an
// empty row or "heights[k]" for a height out of the arm's reach (heights_above_lowest and heights_across_swing: checked
// once the mode is known).
void check_plate_sweep_request(const Robot& robot, const PlateSweepRequest& request);

// check_plate_sweep_request, one modes computation, then one run per height; progress after each.
PlateSweepResult sweep_plate(const Robot& robot, const PlateSweepRequest& request, const SimulationCallbacks& callbacks);

}  // namespace nnm
