#pragma once
// Dormand and Prince's explicit Runge-Kutta pair of order 8 with error estimators of orders 5 and 3 and a dense output
// of order 7 (DOP853: Hairer, Norsett and Wanner, Solving Ordinary Differential Equations I, 2nd ed., 1993, II.10), for
// Y' = F(Y) with Y a matrix: the state in column 0, variational columns after it. For the brake-orbit shots: a non-stiff
// system of a few states at tight tolerances, where CVODES' Adams steps cost more in their vector layer than the
// dynamics does (issue 10).
#include <Eigen/Core>
#include <array>
#include <atomic>
#include <functional>
#include <vector>

namespace nnm {

struct DormandPrinceTolerances {
  double rtol = 1e-12;          // relative, of the state column
  Eigen::VectorXd atol;         // absolute, per row of the state column
  double sensitivity_tol = 0.0;  // relative = absolute, of the other columns; 0 leaves them outside the error test
};

// The state column's interpolant (order 7) on every accepted step of one integration: the state anywhere in [0, t_end]
// afterwards, at the integration's own accuracy (the Magnus monodromy's nodes).
class DenseTrajectory {
 public:
  // y(t) from the interpolant of the step that holds t (the first or last one beyond the ends).
  void state(double t_s, Eigen::Ref<Eigen::VectorXd> y) const;

 private:
  friend class DormandPrince853;
  void clear();
  void append(double start_s, double h_s, const Eigen::MatrixXd& coefficients);

  std::vector<double> start_s_, h_s_;
  std::vector<Eigen::MatrixXd> coefficients_;  // rows x 8 per step; kept between integrations to reuse their storage
};

class DormandPrince853 {
 public:
  // dY = F(Y) for all columns of Y; the dense output's three extra stages need the state column's f(y) only.
  using MatrixRhs = std::function<void(const Eigen::MatrixXd& Y, Eigen::MatrixXd& dY)>;
  using StateRhs = std::function<void(const Eigen::VectorXd& y, Eigen::VectorXd& dy)>;

  // Y is rows x columns. Once *cancel is set, a running integration throws IntegrationInterrupted.
  DormandPrince853(int rows, int columns, MatrixRhs rhs, StateRhs state_rhs, const std::atomic<bool>* cancel = nullptr);

  // From Y0 at t = 0 to t_end > 0; the state column at output_times (increasing, in (0, t_end]) goes to the columns of
  // state_outputs (rows x output_times.size()), every step's interpolant to *trajectory when given (three more
  // evaluations of the state's f per step). Throws IntegrationError if the step size falls below rounding (a non-finite
  // error estimate rejects every step) or after max_steps.
  void integrate(const Eigen::MatrixXd& Y0, double t_end_s, const DormandPrinceTolerances& tolerances,
                 const Eigen::VectorXd& output_times_s, Eigen::MatrixXd& state_outputs,
                 DenseTrajectory* trajectory = nullptr);

  const Eigen::MatrixXd& state() const { return Y_; }  // at t_end
  long steps() const { return steps_; }                // accepted steps of the last integration

  static constexpr long max_steps = 200000;

 private:
  static constexpr int kStages = 12;

  double initial_step(double t_end_s, const DormandPrinceTolerances& tolerances);
  void try_step(double h);
  double error_norm(double h, const DormandPrinceTolerances& tolerances) const;
  void prepare_dense_output(double h);

  int rows_, columns_;
  MatrixRhs rhs_;
  StateRhs state_rhs_;
  const std::atomic<bool>* cancel_;
  Eigen::MatrixXd Y_, Y_new_, Y_stage_, F_new_;  // F_new_: F(Y_new_), the next step's first stage
  std::array<Eigen::MatrixXd, kStages> k_;       // k_[i]: stage i + 1; k_[0] = F(Y_)
  Eigen::MatrixXd increment_, error3_, error5_;    // sum b_i k_i, and the two error estimators' sums
  std::array<Eigen::VectorXd, 3> dense_stage_;      // stages 14 .. 16, state column only
  Eigen::MatrixXd dense_;                           // the interpolant's 8 coefficients, one per column
  Eigen::VectorXd y_dense_work_, f_dense_work_;
  long steps_ = 0;
};

}  // namespace nnm
