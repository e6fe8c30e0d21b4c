#include "engine/sim/plate_sweep.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/common/errors.hpp"
#include "engine/elastic/number_text.hpp"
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
void at_height(std::size_t k, const F& f) {
  try {
    f();
  } catch (const InputError& e) {
    if (e.field() != "impacts.z") throw;
    throw InputError("heights[" + std::to_string(k) + "]", e.reason());
  }
}

}  // namespace

void check_plate_sweep_request(const Robot& robot, const PlateSweepRequest& request) {
  if (request.plate_heights_m.empty()) throw InputError("heights", "must give at least one height");
  if (request.scenario.impacts && request.scenario.impacts->oriented)
    throw InputError("impacts", "the sweep moves a horizontal plate: give impacts.z (or none), not point and normal");
  if (!(request.scenario.duration_s > request.scenario.metric_windows.settle_time_s))
    throw InputError("duration", "must exceed metrics.settle_time (" +
                                     number_text(request.scenario.metric_windows.settle_time_s) +
                                     " s): the sweep measures the hits after it");
  if (!request.scenario.controller.target)
    throw InputError("controller.target", "the sweep needs a target mode: it places the plate along it");
  for (std::size_t k = 0; k < request.plate_heights_m.size(); ++k)
    at_height(k, [&] { check_simulation_request(robot, run_at_height(request, request.plate_heights_m[k])); });
}

PlateSweepResult sweep_plate(const Robot& robot, const PlateSweepRequest& request, const SimulationCallbacks& callbacks) {
  check_plate_sweep_request(robot, request);
  std::vector<SimulationRequest> runs;
  for (double height_m : request.plate_heights_m) runs.push_back(run_at_height(request, height_m));
  PlateSweepResult result;
  const ModesResult modes = compute_needed_modes(robot, runs.front(), modes_needed(robot, runs.front()), callbacks.cancelled);
  result.cancelled = modes.cancelled;
  if (result.cancelled) return result;
  // Every height prepared before any runs: the start's depth under a plate is known once the mode is, and a height
  // that puts the palm inside is refused (heights[k]) before the others' runs are spent.
  std::vector<PreparedScenario> scenarios;
  scenarios.reserve(runs.size());
  for (std::size_t k = 0; k < runs.size(); ++k)
    at_height(k, [&] { scenarios.push_back(prepare_scenario(robot, runs[k], modes)); });
  for (std::size_t k = 0; k < runs.size() && !result.cancelled; ++k) {
    PreparedScenario& scenario = scenarios[k];
    if (k == 0) {
      result.setup = scenario.setup;
      const Eigen::MatrixXd& palm = scenario.target->orbit.p_WTcp_m;  // 0 rows without a TCP
      result.lowest_palm_z_m = palm.rows() == 3 ? palm.row(2).minCoeff() : NAN;
    }
    const SimulationResult run = run_scenario(scenario, runs[k], {nullptr, 0.0, nullptr, callbacks.cancelled});
    result.cancelled = run.stop_reason == SimulationStopReason::cancelled;
    result.points.push_back(measure(run, request.plate_heights_m[k], result.lowest_palm_z_m,
                                    runs[k].metric_windows.settle_time_s, runs[k].controller.target->energy_J));
    if (callbacks.on_progress)
      callbacks.on_progress(static_cast<double>(k + 1) / runs.size(),
                            "plate " + std::to_string(k + 1) + " of " + std::to_string(runs.size()) + " at z* = " +
                                std::to_string(request.plate_heights_m[k]) + " m");
  }
  return result;
}

}  // namespace nnm
