#include "engine/sim/plate_sweep.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/common/errors.hpp"
#include "engine/common/number_text.hpp"
#include "engine/dynamics/kinematics.hpp"
#include "engine/sim/request_checks.hpp"
#include "engine/sim/run_scenario.hpp"
#include "engine/sim/scenario_setup.hpp"

namespace nnm {
namespace {

PlateSweepPoint measure(const SimulationResult& run, double height_m, double lowest_m, double settle_s,
                        double target_J) {
  PlateSweepPoint point;
  point.plate_height_m = height_m;
  point.above_lowest_m = height_m - lowest_m;
  point.stop_reason = run.stop_reason;
  double lost = 0.0;
  for (const ContactRecord& c : run.contacts) {
    if (!c.ended || c.begin_s < settle_s) continue;  // the steady state's hits: their count, loss and peak
    point.peak_force_N = std::max(point.peak_force_N, c.peak_force_N);
    lost += c.dissipated_J;
    ++point.hits;
  }
  point.energy_lost_per_hit_J = point.hits > 0 ? lost / point.hits : NAN;
  point.distance_to_mode_rad = run.metrics.distance_to_mode_rad;
  point.final_energy_J = run.metrics.final_energy_J;
  point.keeps_mode = run.stop_reason == SimulationStopReason::completed && point.final_energy_J >= 0.5 * target_J &&
                     point.distance_to_mode_rad <= kKeepsModeDistance_rad;
  return point;
}

SimulationRequest run_at_height(const PlateSweepRequest& request, double height_m) {
  SimulationRequest run = request.scenario;
  if (!run.impacts) run.impacts = ImpactParams{};
  run.impacts->plate_height_m = height_m;
  return run;
}

// Runs f for the k-th height; an error of the plate's height is the height's (heights[k]).
template <class F>
void at_height(const PlateSweepRequest& request, std::size_t k, const F& f) {
  try {
    f();
  } catch (const InputError& e) {
    if (e.field() != "impacts.z") throw;
    throw InputError(std::string(plate_heights_field(request.origin)) + "[" + std::to_string(k) + "]", e.reason());
  }
}

// The palm's lowest z on the controller's target orbit (NaN without a TCP).
double lowest_palm_z_m(const Robot& robot, const SimulationRequest& run, const ModesResult& modes) {
  for (const NamedModeTarget& named : named_mode_targets(robot, run)) {
    if (named.role != NamedModeTarget::Role::controller_target) continue;
    const Eigen::MatrixXd& palm = mode_point(modes, named).orbit.p_WTcp_m;  // 0 rows without a TCP
    return palm.rows() == 3 ? palm.row(2).minCoeff() : NAN;
  }
  return NAN;  // check_plate_sweep_request requires the target
}

// z* of each height in the base frame; across the swing, the palm's start from the run at the row's lowest height (a
// palm that starts below it is refused there, naming heights_across_swing).
std::vector<double> base_frame_heights_m(const Robot& robot, const PlateSweepRequest& request, const ModesResult& modes,
                                         double lowest_palm_z_m) {
  std::vector<double> heights_m = request.plate_heights_m;
  switch (request.origin) {
    case PlateHeightOrigin::base_frame: break;
    case PlateHeightOrigin::lowest_palm_point:
      for (double& z_m : heights_m) z_m += lowest_palm_z_m;
      break;
    case PlateHeightOrigin::across_swing: {
      const double lo_m = lowest_palm_z_m - kSwingBelowLowest_m;
      const SimulationRequest lowest_run = run_at_height(request, lo_m);
      const PreparedScenario start = [&] {
        try {
          check_simulation_request(robot, lowest_run);
          return prepare_scenario(robot, lowest_run, modes);
        } catch (const InputError& e) {
          if (e.field() != "impacts.z") throw;
          throw InputError("heights_across_swing", "the row begins " + number_text(kSwingBelowLowest_m) +
                                                       " m below the target orbit's lowest palm point: " + e.reason());
        }
      }();
      const int n = start.arm->dof();
      Data data(start.arm->model());
      const double start_z_m =
          frame_placement<double>(start.arm->model(), data, start.x0.head(n), robot.tcp_frame).translation.z();
      const double hi_m = start_z_m - kSwingStartMargin * (start_z_m - lo_m);  // above lo_m: the palm starts above it
      const int count = request.swing_height_count;
      heights_m.resize(count);
      for (int k = 0; k < count; ++k)
        heights_m[k] = count == 1 ? 0.5 * (lo_m + hi_m) : lo_m + (hi_m - lo_m) * k / (count - 1);
      break;
    }
  }
  return heights_m;
}

}  // namespace

const char* plate_heights_field(PlateHeightOrigin origin) {
  switch (origin) {
    case PlateHeightOrigin::base_frame: return "heights";
    case PlateHeightOrigin::lowest_palm_point: return "heights_above_lowest";
    case PlateHeightOrigin::across_swing: return "heights_across_swing";
  }
  return "heights";
}

void check_plate_sweep_request(const Robot& robot, const PlateSweepRequest& request) {
  const bool counted = request.origin == PlateHeightOrigin::across_swing;
  if (counted ? request.swing_height_count < 1 : request.plate_heights_m.empty())
    throw InputError(plate_heights_field(request.origin), "must give at least one height");
  if (request.scenario.impacts && request.scenario.impacts->oriented)
    throw InputError("impacts", "the sweep moves a horizontal plate: give impacts.z (or none), not point and normal");
  if (!(request.scenario.duration_s > request.scenario.metric_windows.settle_time_s))
    throw InputError("duration", "must exceed metrics.settle_time (" +
                                     number_text(request.scenario.metric_windows.settle_time_s) +
                                     " s): the sweep measures the hits after it");
  if (!request.scenario.controller.target)
    throw InputError("controller.target", "the sweep needs a target mode: it places the plate along it");
  switch (request.origin) {
    case PlateHeightOrigin::base_frame:
      for (std::size_t k = 0; k < request.plate_heights_m.size(); ++k)
        at_height(request, k,
                  [&] { check_simulation_request(robot, run_at_height(request, request.plate_heights_m[k])); });
      break;
    case PlateHeightOrigin::across_swing:
    case PlateHeightOrigin::lowest_palm_point:  // the scenario now, each height's reach once the mode is known
      check_simulation_request(robot, run_at_height(request, 0.0));
      for (std::size_t k = 0; k < request.plate_heights_m.size(); ++k)
        if (!std::isfinite(request.plate_heights_m[k]))
          throw InputError("heights_above_lowest[" + std::to_string(k) + "]", "must be finite");
      break;
  }
}

PlateSweepResult sweep_plate(const Robot& robot, const PlateSweepRequest& request, const SimulationCallbacks& callbacks) {
  check_plate_sweep_request(robot, request);
  const SimulationRequest first = run_at_height(request, 0.0);
  PlateSweepResult result;
  const ModesResult modes = compute_needed_modes(robot, first, modes_needed(robot, first), callbacks.cancelled);
  result.cancelled = modes.cancelled;
  if (result.cancelled) return result;
  result.lowest_palm_z_m = lowest_palm_z_m(robot, first, modes);
  const std::vector<double> heights_m = base_frame_heights_m(robot, request, modes, result.lowest_palm_z_m);
  std::vector<SimulationRequest> runs;
  for (double height_m : heights_m) runs.push_back(run_at_height(request, height_m));
  // Every height checked and prepared before any runs: the start's depth under a plate is known once the mode is, and
  // a height that puts the palm inside is refused (heights[k]) before the others' runs are spent.
  std::vector<PreparedScenario> scenarios;
  scenarios.reserve(runs.size());
  for (std::size_t k = 0; k < runs.size(); ++k)
    at_height(request, k, [&] {
      check_simulation_request(robot, runs[k]);
      scenarios.push_back(prepare_scenario(robot, runs[k], modes));
    });
  result.setup = scenarios.front().setup;
  for (std::size_t k = 0; k < runs.size() && !result.cancelled; ++k) {
    PreparedScenario& scenario = scenarios[k];
    const SimulationResult run = run_scenario(scenario, runs[k], {nullptr, 0.0, nullptr, callbacks.cancelled});
    result.cancelled = run.stop_reason == SimulationStopReason::cancelled;
    result.points.push_back(measure(run, heights_m[k], result.lowest_palm_z_m, runs[k].metric_windows.settle_time_s,
                                    runs[k].controller.target->energy_J));
    if (callbacks.on_progress)
      callbacks.on_progress(static_cast<double>(k + 1) / runs.size(),
                            "plate " + std::to_string(k + 1) + " of " + std::to_string(runs.size()) +
                                " at z* = " + std::to_string(heights_m[k]) + " m");
  }
  return result;
}

}  // namespace nnm
