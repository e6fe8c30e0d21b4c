#pragma once
// The fundamental matrix of a second-order system's variational equations S' = A(t) S, S(0) = I, A = [[0, I], [J(t)]]
// (n x n blocks; J = [dq''/dq, dq''/dv], n x 2n), by the sixth-order Magnus integrator with three Gauss-Legendre nodes
// per step (Blanes, Casas and Ros, BIT 40, 2000): S_{k+1} = exp(Omega_k) S_k. The exponential follows the solutions'
// oscillation exactly where A is frozen, so the steps follow A's variation (along a slow orbit: the orbit's), not its
// largest frequency (issue 10). Step control by the fourth-order exponent from the same nodes. A's identity block
// cancels in the differences of its nodes: the commutators take a quarter to a half of a general one's products.
#include <Eigen/Core>
#include <array>
#include <atomic>
#include <functional>

#include "engine/modes/matrix_exponential.hpp"
#include "engine/modes/small_products.hpp"

namespace nnm {

class MagnusIntegrator {
 public:
  // J at a step's three nodes side by side, [J(t_1), J(t_2), J(t_3)], into J (n x 6n).
  using NodeJacobians = std::function<void(const std::array<double, 3>& t_s, Eigen::MatrixXd& J)>;

  // Once *cancel is set, a running integration throws IntegrationInterrupted.
  MagnusIntegrator(int dof, NodeJacobians node_jacobians, const std::atomic<bool>* cancel = nullptr);

  // S(t_end) (2n x 2n) from S(0) = I, first trying a step of first_step_s. Each step's Omega_6 - Omega_4 (the
  // fourth-order exponent's local error, an upper bound on the sixth's) stays within tol in its largest entry, in the
  // coordinates where Omega's rows and columns are balanced (those the exponential is computed in). Throws
  // IntegrationError when the step size falls below rounding or after max_steps.
  const RowMatrix& fundamental_matrix(double t_end_s, double first_step_s, double tol);
  long steps() const { return steps_; }  // accepted steps of the last integration

  static constexpr long max_steps = 100000;

 private:
  // Omega_ (sixth order) of the step [t, t + h], its balancing balance_ (and its inverse), and the largest entry of
  // balance_^-1 (Omega_6 - Omega_4) balance_.
  double magnus_exponent(double t_s, double h_s);
  // [a1_, Z] from a1_'s blocks, Z's first zero_rows rows zero.
  void commutator_with_a1(const RowMatrix& Z, Eigen::Index zero_rows, RowMatrix& out) const;

  int n_;
  NodeJacobians node_jacobians_;
  const std::atomic<bool>* cancel_;
  MatrixExponential exponential_;
  Eigen::MatrixXd J_;
  RowMatrix S_, a1_, a2_, a3_, C1_, X_, Y_, Omega_, product_;
  Eigen::VectorXd balance_, balance_inverse_;
  long steps_ = 0;
};

}  // namespace nnm
