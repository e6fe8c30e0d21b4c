#pragma once
// Conservative systems with a constant mass matrix and a closed-form potential, whose modes are known: they test the
// mode code against exact answers.
#include <functional>

#include "engine/modes/conservative_system.hpp"

namespace nnm {

// M q'' + dV/dq = 0 with constant M and V, dV/dq, d^2V/dq^2 given as functions.
class ConstantMassSystem final : public ConservativeSystem {
 public:
  struct Potential {
    std::function<double(const Eigen::VectorXd& q)> value;
    std::function<Eigen::VectorXd(const Eigen::VectorXd& q)> gradient;
    std::function<Eigen::MatrixXd(const Eigen::VectorXd& q)> hessian;
  };
  ConstantMassSystem(Eigen::MatrixXd mass, Potential potential);

  int dof() const override { return static_cast<int>(mass_.rows()); }
  std::unique_ptr<ConservativeSystem> clone() const override;
  const Eigen::MatrixXd& mass_matrix(ConstVector q) override;
  double potential(ConstVector q) override;
  const Eigen::VectorXd& potential_gradient(ConstVector q) override;
  const Eigen::MatrixXd& potential_hessian(ConstVector q) override;
  const Eigen::VectorXd& acceleration(ConstVector q, ConstVector v) override;
  void acceleration_derivatives(ConstVector q, ConstVector v, Eigen::Ref<Eigen::VectorXd> qdd,
                                Eigen::Ref<Eigen::MatrixXd> dqdd_dq, Eigen::Ref<Eigen::MatrixXd> dqdd_dv) override;

 private:
  Eigen::MatrixXd mass_, mass_inverse_;
  Potential potential_;
  Eigen::VectorXd gradient_, qdd_;
  Eigen::MatrixXd hessian_;
};

// m x'' + k x + k3 x^3 = 0: V = k x^2 / 2 + k3 x^4 / 4.
ConstantMassSystem duffing_oscillator(double m, double k, double k3);

// Kerschen et al. (MSSP 2009): x1'' + 2 x1 - x2 + 0.5 x1^3 = 0, x2'' + 2 x2 - x1 = 0.
ConstantMassSystem kerschen_two_dof();

// M q'' + K q = 0.
ConstantMassSystem linear_system(const Eigen::MatrixXd& M, const Eigen::MatrixXd& K);

}  // namespace nnm
