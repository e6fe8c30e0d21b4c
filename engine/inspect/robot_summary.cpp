#include "engine/inspect/robot_summary.hpp"

#include "engine/common/errors.hpp"
#include "engine/dynamics/crba.hpp"
#include "engine/dynamics/energy.hpp"
#include "engine/dynamics/kinematics.hpp"
#include "engine/dynamics/rnea.hpp"

namespace nnm {

RobotSummary summarize_robot(const Robot& robot, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                             const Eigen::VectorXd& sigma_rad) {
  const int n = robot.dof();
  if (q.size() != n) throw InputError("q", "needs " + std::to_string(n) + " values");
  if (qd.size() != n) throw InputError("qd", "needs " + std::to_string(n) + " values");
  const std::vector<ElasticElement> elements = elastic_elements_at(robot, sigma_rad);
  const Model& model = robot.rigid;
  Data data(model);
  RobotSummary summary;
  summary.M = crba(model, data, q);
  summary.g = gravity_torque(model, data, q);
  summary.h = nonlinear_effects(model, data, q, qd);
  const RigidTransform<double>& X_WTcp = frame_placement(model, data, q, robot.tcp_frame);
  summary.p_WTcp = X_WTcp.translation;
  summary.R_WTcp = X_WTcp.rotation;
  summary.gravity_potential_J = gravity_potential_energy(model, data, q);
  for (const Body& body : model.bodies) summary.total_mass_kg += body.inertia.mass_kg;
  for (int i = 0; i < n; ++i) {
    const DeflectionBound bound = elastic_deflection_bound(elements[i]);
    summary.elastic.push_back(ElasticSummary{model.bodies[i].joint_name, elastic_type_name(elements[i]), sigma_rad[i],
                                             elastic_stiffness(elements[i], 0.0),
                                             std::min(-bound.lower_rad, bound.upper_rad)});
  }
  return summary;
}

}  // namespace nnm
