#pragma once
// The elastic arm with its motors locked at theta_0 (physics.md eq. 4): V(q) = V_g(q) + sum U_i(theta_0,i - q_i).
#include <memory>

#include "engine/dynamics/autodiff.hpp"
#include "engine/dynamics/derivatives.hpp"
#include "engine/modes/conservative_system.hpp"
#include "engine/plant/elastic_arm.hpp"

namespace nnm {

class LockedMotorArm final : public ConservativeSystem {
 public:
  LockedMotorArm(std::shared_ptr<const ElasticArm> arm, Eigen::VectorXd theta0_rad);

  int dof() const override { return arm_->dof(); }
  std::unique_ptr<ConservativeSystem> clone() const override;
  const Eigen::MatrixXd& mass_matrix(ConstVector q) override;
  double potential(ConstVector q) override;
  const Eigen::VectorXd& potential_gradient(ConstVector q) override;
  const Eigen::MatrixXd& potential_hessian(ConstVector q) override;
  const Eigen::VectorXd& acceleration(ConstVector q, ConstVector v) override;
  void acceleration_derivatives(ConstVector q, ConstVector v, Eigen::Ref<Eigen::VectorXd> qdd,
                                Eigen::Ref<Eigen::MatrixXd> dqdd_dq, Eigen::Ref<Eigen::MatrixXd> dqdd_dv) override;
  std::optional<Eigen::Vector3d> tcp_position(ConstVector q) override;

  const ElasticArm& arm() const { return *arm_; }
  const Eigen::VectorXd& theta0_rad() const { return theta0_; }

 private:
  std::shared_ptr<const ElasticArm> arm_;
  Eigen::VectorXd theta0_;
  ElasticArmData data_;
  ForwardDynamicsDerivativesData derivatives_;
  DataTpl<AdScalar> ad_data_;
  AdVector q_ad_;
  Eigen::VectorXd gradient_;
  Eigen::MatrixXd hessian_;
};

}  // namespace nnm
