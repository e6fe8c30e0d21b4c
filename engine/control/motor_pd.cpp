#include "engine/control/motor_pd.hpp"

#include <Eigen/LU>

#include "engine/common/errors.hpp"
#include "engine/dynamics/autodiff.hpp"
#include "engine/dynamics/rnea.hpp"

namespace nnm {

StaticTorque static_torque_about(const ElasticArm& arm, const Eigen::VectorXd& q_ref_rad,
                                 const Eigen::VectorXd& theta_ref_rad) {
  const int n = arm.dof();
  DataTpl<AdScalar> data(arm.model());
  AdVector q_ad;
  seed_ad_vector(q_ref_rad, n, 0, q_ad);
  const AdVector& g_ad = gravity_torque<AdScalar>(arm.model(), data, q_ad);
  Eigen::MatrixXd dg_dq(n, n);
  Eigen::VectorXd g(n);
  for (int i = 0; i < n; ++i) {
    g(i) = g_ad(i).value();
    dg_dq.row(i) = g_ad(i).derivatives().transpose();
  }
  const Eigen::MatrixXd Psi = elastic_stiffnesses(arm, theta_ref_rad - q_ref_rad).asDiagonal();
  const Eigen::MatrixXd H = dg_dq + Psi;
  StaticTorque torque;
  torque.theta_ref_rad = theta_ref_rad;
  torque.tau_ref_Nm = g;
  torque.dtau_dtheta_Nm_rad = Psi * (Eigen::MatrixXd::Identity(n, n) - H.partialPivLu().solve(Psi));
  return torque;
}

MotorPd motor_pd_with_gains(const Robot& robot, const std::vector<double>& kp_Nm_rad,
                            const std::vector<double>& kd_Nms_rad, const std::string& field) {
  const auto pick = [&](const std::vector<double>& given, const Eigen::VectorXd& model, const std::string& key) {
    if (given.empty()) return model;
    if (static_cast<int>(given.size()) != robot.dof())
      throw InputError(field + "." + key, "must have " + std::to_string(robot.dof()) + " entries");
    const Eigen::VectorXd gains = Eigen::Map<const Eigen::VectorXd>(given.data(), robot.dof());
    if (!gains.allFinite() || (gains.array() < 0.0).any())
      throw InputError(field + "." + key, "must be finite and not negative");
    return gains;
  };
  return {pick(kp_Nm_rad, robot.motor_kp_Nm_rad, "kp"), pick(kd_Nms_rad, robot.motor_kd_Nms_rad, "kd")};
}

}  // namespace nnm
