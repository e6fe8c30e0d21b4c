#pragma once
// The fundamental matrix of a linear system S' = A(t) S, S(0) = I, by the sixth-order Magnus integrator with three
// Gauss-Legendre nodes per step (Blanes, Casas and Ros, BIT 40, 2000): S_{k+1} = exp(Omega_k) S_k. The exponential
// follows the solutions' oscillation exactly where A is frozen, so the steps follow A's variation (along a slow orbit:
// the orbit's), not its largest frequency (issue 10). Step control by the fourth-order exponent from the same nodes.
#include <Eigen/Core>
#include <atomic>
#include <functional>

namespace nnm {

class MagnusIntegrator {
 public:
  // A(t) into A (dimension x dimension).
  using SystemMatrix = std::function<void(double t_s, Eigen::MatrixXd& A)>;

  // Once *cancel is set, a running integration throws IntegrationInterrupted.
  MagnusIntegrator(int dimension, SystemMatrix system_matrix, const std::atomic<bool>* cancel = nullptr);

  // S(t_end) from S(0) = I, first trying a step of first_step_s. Each step's Omega_6 - Omega_4 (the fourth-order
  // exponent's local error, an upper bound on the sixth's) stays within tol in its largest entry, in the coordinates
  // where Omega's rows and columns are balanced (those the exponential is computed in). Throws IntegrationError when
  // the step size falls below rounding or after max_steps.
  const Eigen::MatrixXd& fundamental_matrix(double t_end_s, double first_step_s, double tol);
  long steps() const { return steps_; }  // accepted steps of the last integration

  static constexpr long max_steps = 100000;

 private:
  // Omega_ (sixth order) of the step [t, t + h], its balancing balance_, and the largest entry of
  // balance_^-1 (Omega_6 - Omega_4) balance_.
  double magnus_exponent(double t_s, double h_s);

  SystemMatrix system_matrix_;
  const std::atomic<bool>* cancel_;
  Eigen::MatrixXd S_, A1_, A2_, A3_, a1_, a2_, a3_, C1_, X_, Y_, Omega_, product_;
  Eigen::VectorXd balance_;
  long steps_ = 0;
};

}  // namespace nnm
