#include "engine/sim/compare.hpp"

#include <chrono>

#include "engine/common/errors.hpp"
#include "engine/sim/request_checks.hpp"
#include "engine/sim/run_scenario.hpp"
#include "engine/sim/scenario_setup.hpp"

namespace nnm {

ComparisonResult compare(const Robot& robot, const ComparisonRequest& request, const SimulationCallbacks& callbacks) {
  const auto start = std::chrono::steady_clock::now();
  check_comparison_request(robot, request);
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
  base.metric_windows = request.metric_windows;

  // One modes computation serves every run.
  const ModesResult modes = compute_needed_modes(robot, base, modes_needed(robot, base), callbacks.cancelled);
  EspTrackingParams esp;
  esp.reference = request.esp_reference;
  esp.reference_step_s = request.esp_reference_step_s;
  const ControllerParams controllers[] = {EnergyPumpingParams{}, esp, NonModalParams{}, EspDampingRegulationParams{}};
  ComparisonResult result;
  result.friction = request.friction;
  result.esp_reference = request.esp_reference;
  result.metric_windows = request.metric_windows;
  if (modes.cancelled) return result;  // no rows: stopped before the first run
  for (std::size_t k = 0; k < std::size(controllers); ++k) {
    SimulationRequest run = base;
    run.controller.params = controllers[k];
    PreparedScenario scenario = prepare_scenario(robot, run, modes);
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
