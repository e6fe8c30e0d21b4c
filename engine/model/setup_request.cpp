#include "engine/model/setup_request.hpp"

#include <string>

#include "engine/common/errors.hpp"

namespace nnm {
namespace {

void check_joint_angles(const Eigen::VectorXd& angles_rad, int n, const char* field) {
  if (angles_rad.size() != n) throw InputError(field, "must have " + std::to_string(n) + " entries");
  if (!angles_rad.allFinite()) throw InputError(field, "must be finite");
}

}  // namespace

SetupRequest preset_setup(const Preset& preset) { return {preset.sigma_rad, preset.q_eq_rad, std::nullopt}; }

void validate_setup(const Robot& robot, const SetupRequest& setup) {
  check_sigma(robot, setup.sigma_rad);
  if (setup.q_eq_rad.has_value() == setup.theta_rad.has_value())
    throw InputError("q_eq_deg", "give exactly one of preset, q_eq_deg and theta_deg");
  if (setup.q_eq_rad) check_joint_angles(*setup.q_eq_rad, robot.dof(), "q_eq_deg");
  else check_joint_angles(*setup.theta_rad, robot.dof(), "theta_deg");
}

}  // namespace nnm
