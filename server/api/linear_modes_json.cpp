#include "server/api/linear_modes_json.hpp"

#include <memory>
#include <optional>

#include "engine/model/json_fields.hpp"
#include "engine/modes/linear_modes.hpp"
#include "engine/modes/locked_motor_arm.hpp"
#include "engine/modes/equilibrium.hpp"
#include "server/api/modes_json.hpp"
#include "server/api/setup_json.hpp"

namespace nnm::api {

nlohmann::json linear_modes_answer(const nlohmann::json& body, const Robot& robot) {
  // only the setup: generators, energies and budgets mean nothing here and are refused, not ignored
  json_fields::require_keys_within(body, "", {"model", "preset", "sigma_deg", "q_eq_deg", "theta_deg"});
  const SetupRequest setup = setup_request_from_json(body, robot);
  const auto arm = std::make_shared<const ElasticArm>(make_elastic_arm(robot, setup.sigma_rad));
  ModesResult linear;
  linear.equilibrium = resolve_equilibrium(*arm, setup);
  linear.deflection_bounds = arm->deflection_bounds;
  LockedMotorArm system(arm, linear.equilibrium.theta_rad);
  linear.linear_modes = linear_modes(system, linear.equilibrium.q_rad);
  // the modes result's own joints, equilibrium and linear_modes, without the generators it has none of
  nlohmann::json answer = modes_result_to_json(linear, robot);
  for (const char* key : {"generators", "timing", "cancelled"}) answer.erase(key);
  const std::optional<Eigen::Vector3d> p_WTcp_m = system.tcp_position(linear.equilibrium.q_rad);
  answer["p_WTcp_m"] = p_WTcp_m ? nlohmann::json({p_WTcp_m->x(), p_WTcp_m->y(), p_WTcp_m->z()}) : nlohmann::json(nullptr);
  return answer;
}

}  // namespace nnm::api
