#include "engine/sim/compare.hpp"

#include <algorithm>
#include <chrono>

#include "engine/common/errors.hpp"
#include "engine/common/number_text.hpp"
#include "engine/sim/request_checks.hpp"
#include "engine/sim/run_scenario.hpp"
#include "engine/sim/scenario_setup.hpp"

namespace nnm {

namespace {

// An error of the runs' simulation request named by the comparison's own field: its mode is both the initial state
// and the controllers' target.
template <class Stage>
auto comparison_fields(Stage&& stage) {
  try {
    return stage();
  } catch (const InputError& e) {
    const std::string& field = e.field();
    if (field == "initial.energy" || field == "controller.target.energy") throw InputError("energy", e.reason());
    if (field == "initial.on_generator" || field == "controller.target.generator") throw InputError("generator", e.reason());
    throw;
  }
}

}  // namespace

void check_comparison(const Robot& robot, const ComparisonRequest& request) {
  check_comparison_request(robot, request);
  const MetricWindows& windows = request.metric_windows;
  const double shortest_s = std::max(windows.settle_time_s, windows.power_start_s) + kMinComparisonWindowS;
  if (!(request.duration_s >= shortest_s))
    throw InputError("duration", "must be at least " + number_text(shortest_s) + " s: the metrics start at " +
                                     number_text(shortest_s - kMinComparisonWindowS) + " s and need " +
                                     number_text(kMinComparisonWindowS) + " s after it");
}

MetricWindows comparison_windows(const ComparisonRequest& request) {
  MetricWindows windows = request.metric_windows;
  windows.power_end_s = std::min(windows.power_end_s, request.duration_s);
  return windows;
}

ComparisonResult compare(const Robot& robot, const ComparisonRequest& request, const SimulationCallbacks& callbacks) {
  const auto start = std::chrono::steady_clock::now();
  check_comparison(robot, request);
  SimulationRequest base;
  base.setup = request.setup;
  base.initial.kind = InitialState::Kind::on_generator;
  base.initial.mode = request.target;
  base.controller.target = request.target;
  const double friction_scale = request.friction == FrictionLevel::doubled ? 2.0 : 1.0;
  base.friction.motor_Nms_rad = robot.motor_friction_Nms_rad * friction_scale;
  base.friction.link_Nms_rad = robot.link_friction_Nms_rad * friction_scale;
  base.duration_s = request.duration_s;
  base.sample_rate_Hz = request.sample_rate_Hz;
  base.metric_windows = comparison_windows(request);

  // One modes computation serves every run.
  const ModesResult modes =
      comparison_fields([&] { return compute_needed_modes(robot, base, modes_needed(robot, base), callbacks.cancelled); });
  EspTrackingParams esp;
  esp.reference = request.esp_reference;
  esp.reference_step_s = request.esp_reference_step_s;
  const ControllerParams controllers[] = {EnergyPumpingParams{}, esp, NonModalParams{}, EspDampingRegulationParams{}};
  ComparisonResult result;
  result.friction = request.friction;
  result.esp_reference = request.esp_reference;
  result.metric_windows = base.metric_windows;
  if (modes.cancelled) return result;  // no rows: stopped before the first run
  for (std::size_t k = 0; k < std::size(controllers); ++k) {
    SimulationRequest run = base;
    run.controller.params = controllers[k];
    PreparedScenario scenario = comparison_fields([&] { return prepare_scenario(robot, run, modes); });
    if (k == 0) result.setup = scenario.setup;
    SimulationCallbacks run_callbacks = callbacks;
    if (callbacks.on_progress)
      run_callbacks.on_progress = [&, k](double fraction, const std::string& message) {
        callbacks.on_progress((static_cast<double>(k) + fraction) / std::size(controllers),
                              std::string(controller_type_name(controllers[k])) + ": " + message);
      };
    const SimulationResult simulated = run_scenario(scenario, run, run_callbacks);
    result.rows.push_back({controller_type_name(controllers[k]), simulated.metrics, simulated.stop_reason,
                           simulated.integration_time_s});
    if (simulated.stop_reason == SimulationStopReason::cancelled) break;
  }
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

const char* friction_level_name(FrictionLevel level) {
  return level == FrictionLevel::doubled ? "doubled" : "baseline";
}

}  // namespace nnm
