#include "engine/sim/simulate.hpp"

#include <chrono>

#include "engine/common/errors.hpp"
#include "engine/sim/request_checks.hpp"
#include "engine/sim/run_scenario.hpp"
#include "engine/sim/scenario_setup.hpp"

namespace nnm {

SimulationResult simulate(const Robot& robot, const SimulationRequest& request, const SimulationCallbacks& callbacks) {
  const auto start = std::chrono::steady_clock::now();
  check_simulation_request(robot, request);  // before the modes, which take seconds
  const ModesResult modes = compute_needed_modes(robot, request, modes_needed(robot, request), callbacks.cancelled);
  if (modes.cancelled) {
    SimulationResult cancelled;
    cancelled.stop_reason = SimulationStopReason::cancelled;
    cancelled.stop_message = "cancelled while computing the target mode";
    return cancelled;
  }
  PreparedScenario scenario = prepare_scenario(robot, request, modes);
  SimulationResult result = run_scenario(scenario, request, callbacks);
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

PlatePlane plate_plane(const ImpactParams& plate) {
  if (!plate.oriented) return {Eigen::Vector3d(0.0, 0.0, plate.plate_height_m), Eigen::Vector3d::UnitZ()};
  return {plate.plane.point_W, plate.plane.normal_W.stableNormalized()};  // no overflow at 1e160
}

const char* stop_reason_name(SimulationStopReason reason) {
  switch (reason) {
    case SimulationStopReason::completed: return "completed";
    case SimulationStopReason::cancelled: return "cancelled";
    case SimulationStopReason::deflection_bound: return "deflection_bound";
    case SimulationStopReason::integrator_failure: return "integrator_failure";
  }
  return "unknown";
}

const char* event_kind_name(SimulationEventKind kind) {
  switch (kind) {
    case SimulationEventKind::contact_begin: return "contact_begin";
    case SimulationEventKind::contact_end: return "contact_end";
    case SimulationEventKind::controller_switch: return "controller_switch";
    case SimulationEventKind::joint_limit_reached: return "joint_limit_reached";
    case SimulationEventKind::joint_limit_left: return "joint_limit_left";
    case SimulationEventKind::deflection_bound: return "deflection_bound";
    case SimulationEventKind::saturation_begin: return "saturation_begin";
    case SimulationEventKind::saturation_end: return "saturation_end";
  }
  return "unknown";
}

const char* controller_type_name(const ControllerParams& params) {
  return std::visit([](const auto& p) { return std::decay_t<decltype(p)>::kType; }, params);
}

}  // namespace nnm
