#include "engine/modes/analytic_systems.hpp"

#include <Eigen/Cholesky>
#include <cmath>

namespace nnm {

ConstantMassSystem::ConstantMassSystem(Eigen::MatrixXd mass, Potential potential)
    : mass_(std::move(mass)),
      mass_inverse_(mass_.llt().solve(Eigen::MatrixXd::Identity(mass_.rows(), mass_.cols()))),
      potential_(std::move(potential)),
      gradient_(Eigen::VectorXd::Zero(mass_.rows())),
      qdd_(Eigen::VectorXd::Zero(mass_.rows())),
      hessian_(Eigen::MatrixXd::Zero(mass_.rows(), mass_.rows())) {}

std::unique_ptr<ConservativeSystem> ConstantMassSystem::clone() const {
  return std::make_unique<ConstantMassSystem>(*this);
}

const Eigen::MatrixXd& ConstantMassSystem::mass_matrix(ConstVector) { return mass_; }

double ConstantMassSystem::potential(ConstVector q) { return potential_.value(q); }

const Eigen::VectorXd& ConstantMassSystem::potential_gradient(ConstVector q) {
  gradient_ = potential_.gradient(q);
  return gradient_;
}

const Eigen::MatrixXd& ConstantMassSystem::potential_hessian(ConstVector q) {
  hessian_ = potential_.hessian(q);
  return hessian_;
}

const Eigen::VectorXd& ConstantMassSystem::acceleration(ConstVector q, ConstVector) {
  qdd_.noalias() = -mass_inverse_ * potential_.gradient(q);
  return qdd_;
}

void ConstantMassSystem::acceleration_derivatives(ConstVector q, ConstVector v, Eigen::Ref<Eigen::VectorXd> qdd,
                                                  Eigen::Ref<Eigen::MatrixXd> dqdd_dq,
                                                  Eigen::Ref<Eigen::MatrixXd> dqdd_dv) {
  qdd = acceleration(q, v);
  dqdd_dq.noalias() = -mass_inverse_ * potential_.hessian(q);
  dqdd_dv.setZero();
}

ConstantMassSystem duffing_oscillator(double m, double k, double k3) {
  ConstantMassSystem::Potential V;
  V.value = [k, k3](const Eigen::VectorXd& q) { return 0.5 * k * q(0) * q(0) + 0.25 * k3 * std::pow(q(0), 4); };
  V.gradient = [k, k3](const Eigen::VectorXd& q) {
    return Eigen::VectorXd::Constant(1, k * q(0) + k3 * q(0) * q(0) * q(0));
  };
  V.hessian = [k, k3](const Eigen::VectorXd& q) { return Eigen::MatrixXd::Constant(1, 1, k + 3.0 * k3 * q(0) * q(0)); };
  return ConstantMassSystem(Eigen::MatrixXd::Constant(1, 1, m), std::move(V));
}

ConstantMassSystem kerschen_two_dof() {
  // V = x1^2 + x2^2 - x1 x2 + x1^4 / 8.
  ConstantMassSystem::Potential V;
  V.value = [](const Eigen::VectorXd& x) {
    return x(0) * x(0) + x(1) * x(1) - x(0) * x(1) + std::pow(x(0), 4) / 8.0;
  };
  V.gradient = [](const Eigen::VectorXd& x) {
    return Eigen::Vector2d(2.0 * x(0) - x(1) + 0.5 * x(0) * x(0) * x(0), 2.0 * x(1) - x(0)).eval();
  };
  V.hessian = [](const Eigen::VectorXd& x) {
    Eigen::Matrix2d H;
    H << 2.0 + 1.5 * x(0) * x(0), -1.0, -1.0, 2.0;
    return Eigen::MatrixXd(H);
  };
  return ConstantMassSystem(Eigen::MatrixXd::Identity(2, 2), std::move(V));
}

ConstantMassSystem linear_system(const Eigen::MatrixXd& M, const Eigen::MatrixXd& K) {
  ConstantMassSystem::Potential V;
  V.value = [K](const Eigen::VectorXd& q) { return 0.5 * q.dot(K * q); };
  V.gradient = [K](const Eigen::VectorXd& q) { return (K * q).eval(); };
  V.hessian = [K](const Eigen::VectorXd&) { return K; };
  return ConstantMassSystem(M, std::move(V));
}

}  // namespace nnm
