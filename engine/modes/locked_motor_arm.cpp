#include "engine/modes/locked_motor_arm.hpp"

#include "engine/dynamics/crba.hpp"
#include "engine/dynamics/kinematics.hpp"
#include "engine/dynamics/rnea.hpp"

namespace nnm {

LockedMotorArm::LockedMotorArm(std::shared_ptr<const ElasticArm> arm, Eigen::VectorXd theta0_rad)
    : arm_(std::move(arm)),
      theta0_(std::move(theta0_rad)),
      data_(*arm_),
      derivatives_(arm_->model()),
      ad_data_(arm_->model()),
      q_ad_(arm_->dof()),
      gradient_(Eigen::VectorXd::Zero(arm_->dof())),
      hessian_(Eigen::MatrixXd::Zero(arm_->dof(), arm_->dof())) {}

std::unique_ptr<ConservativeSystem> LockedMotorArm::clone() const {
  return std::make_unique<LockedMotorArm>(arm_, theta0_);
}

const Eigen::MatrixXd& LockedMotorArm::mass_matrix(ConstVector q) {
  return crba<double>(arm_->model(), data_.dynamics, q);
}

double LockedMotorArm::potential(ConstVector q) { return link_potential_energy<double>(*arm_, data_, q, theta0_); }

const Eigen::VectorXd& LockedMotorArm::potential_gradient(ConstVector q) {
  // dV/dq = g(q) - psi(theta_0 - q).
  gradient_ = gravity_torque<double>(arm_->model(), data_.dynamics, q);
  gradient_ -= elastic_torques<double>(*arm_, data_, q, theta0_);
  return gradient_;
}

const Eigen::MatrixXd& LockedMotorArm::potential_hessian(ConstVector q) {
  // d^2V/dq^2 = dg/dq + diag(psi'(theta_0 - q)), dg/dq by forward-mode AD of the gravity torque.
  const int n = dof();
  seed_ad_vector(q, n, 0, q_ad_);
  const AdVector& g_ad = gravity_torque<AdScalar>(arm_->model(), ad_data_, q_ad_);
  for (int i = 0; i < n; ++i) hessian_.row(i) = g_ad(i).derivatives().head(n).transpose();
  hessian_ = 0.5 * (hessian_ + hessian_.transpose()).eval();
  hessian_.diagonal() += elastic_stiffnesses(*arm_, theta0_ - q);
  return hessian_;
}

const Eigen::VectorXd& LockedMotorArm::acceleration(ConstVector q, ConstVector v) {
  return link_acceleration<double>(*arm_, data_, q, v, theta0_, Eigen::VectorXd(), Eigen::VectorXd());
}

void LockedMotorArm::acceleration_derivatives(ConstVector q, ConstVector v, Eigen::Ref<Eigen::VectorXd> qdd,
                                              Eigen::Ref<Eigen::MatrixXd> dqdd_dq, Eigen::Ref<Eigen::MatrixXd> dqdd_dv) {
  // tau = psi(theta_0 - q) depends on q: dqdd/dq = ABA_q - M^-1 diag(psi').
  const Eigen::VectorXd& tau = elastic_torques<double>(*arm_, data_, q, theta0_);
  const ForwardDynamicsDerivatives& d = forward_dynamics_derivatives(arm_->model(), derivatives_, q, v, tau);
  qdd = d.qdd;
  dqdd_dq = d.dqdd_dq;
  for (int j = 0; j < dof(); ++j)
    dqdd_dq.col(j) -= elastic_stiffness(arm_->elements[j], data_.phi(j)) * d.dqdd_dtau.col(j);
  dqdd_dv = d.dqdd_dv;
}

std::optional<Eigen::Vector3d> LockedMotorArm::tcp_position(ConstVector q) {
  if (arm_->robot.tcp_frame < 0) return std::nullopt;
  return frame_placement<double>(arm_->model(), data_.dynamics, q, arm_->robot.tcp_frame).translation;
}

}  // namespace nnm
