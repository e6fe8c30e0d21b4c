#pragma once
// The simulation's stiff integrator: variable-step, variable-order BDF (orders 1..5) in backward-difference form
// (Shampine and Reichelt's ode15s with kappa = 0: differences rescaled when the step changes), a simplified Newton
// iteration on a reused Jacobian (CVODE's rule for a stale Newton matrix), CVODE's weighted RMS norm, dense output from
// the differences and root finding on it (CVODE's Illinois iteration). Why not CVODE itself: Debian's libsundials 6.4.1
// is compiled at -O0, and its step logic cost 15 000 instructions a step of a 17-state closed loop, more than the
// closed loop's own right-hand side.
#include <Eigen/Core>
#include <functional>
#include <limits>
#include <vector>

#include "engine/common/dense_lu.hpp"

namespace nnm {

struct BdfOptions {
  double rtol = 1e-6;                                          // relative tolerance of every component
  double atol = 1e-7;                                          // absolute tolerance of every component
  double max_step = std::numeric_limits<double>::infinity();   // largest step
  int max_error_test_failures = 7;                             // in one step, before it fails (CVODE's mxnef)
  int max_convergence_failures = 10;                           // in one step, before it fails (CVODE's maxncf)
};

class BdfIntegrator {
 public:
  using ConstVectorRef = const Eigen::Ref<const Eigen::VectorXd>&;
  using VectorRef = Eigen::Ref<Eigen::VectorXd>;
  using Rhs = std::function<void(double t, ConstVectorRef y, VectorRef ydot)>;
  using Jacobian = std::function<void(double t, ConstVectorRef y, Eigen::Ref<Eigen::MatrixXd> dfdy)>;
  using RootFunctions = std::function<void(double t, ConstVectorRef y, VectorRef g)>;
  enum class Stop { reached, root };

  BdfIntegrator(int size, Rhs rhs, Jacobian jacobian, const BdfOptions& options);

  // Restarts at (t0, y0) at order 1; nothing is evaluated before the next step().
  void reset(double t0, ConstVectorRef y0);
  // count root functions g(t, y), each found where it changes sign (rising or falling).
  void set_roots(int count, RootFunctions g);
  // No step ends past t_stop.
  void set_stop_time(double t_stop) { t_stop_ = t_stop; }
  // Polled before every evaluation: once it answers true, step() ends with IntegrationInterrupted.
  void set_interrupt(std::function<bool()> interrupted) { interrupted_ = std::move(interrupted); }

  // To the end of the next step, or to the first root before it (the rest of that step comes with the next call).
  // Throws IntegrationError when a step cannot be completed, and whatever the callbacks throw.
  Stop step();

  double time() const { return t_out_; }
  const Eigen::VectorXd& state() const { return y_out_; }
  // y(t) for t within the last step (dense output, a polynomial of degree last_order()).
  void interpolate(double t, VectorRef out) const;
  int last_order() const { return k_; }
  // Per root function: +1 / -1 where it crossed rising / falling at the last Stop::root, else 0.
  const std::vector<int>& roots_found() const { return roots_found_; }
  // Steps since the last reset.
  long steps() const { return steps_; }

 private:
  enum class NewtonResult { converged, failed };
  void start();
  NewtonResult newton(double t_new);
  void take_step();
  void accept(double t_new, double err);
  void choose_next_step(double err);
  void rescale(double h_new);
  void restart_at_order_one(double h_new, double h_min);
  bool factorize();
  void refresh_jacobian(double t, const Eigen::VectorXd& y);
  void poll_interrupt() const;
  void evaluate_rhs(double t, const Eigen::VectorXd& y, Eigen::VectorXd& f);
  void evaluate_roots(double t, const Eigen::VectorXd& y, Eigen::VectorXd& g);
  void set_weights();
  double weighted_rms(const Eigen::VectorXd& v) const;
  void require_step_above(double h_new, double h_min) const;
  Stop look_for_root(double t_left);
  Stop reach_step_end();
  void activate_roots();
  // Root function i changed sign (or reached zero) from g_before to g_after.
  bool crossed(int i, double g_before, double g_after) const {
    return root_active_[i] && ((g_before < 0.0 && g_after >= 0.0) || (g_before > 0.0 && g_after <= 0.0));
  }

  int n_;
  Rhs rhs_;
  Jacobian jacobian_;
  RootFunctions roots_;
  std::function<bool()> interrupted_;
  BdfOptions options_;
  // The integrator's own step end (t_, y_) and what the caller sees (t_out_, y_out_: a root inside the last step).
  double t_ = 0.0, t_out_ = 0.0, h_ = 0.0, t_stop_ = std::numeric_limits<double>::infinity();
  int k_ = 1, k_next_ = 1;
  double h_next_ = 0.0;
  int steps_at_this_h_ = 0;
  long steps_ = 0;
  bool started_ = false, jacobian_current_ = false, rate_known_ = false;
  double rate_ = 0.0;                 // the Newton iteration's convergence rate
  double gamma_factorized_ = 0.0;     // h / gamma_k of the factorized Newton matrix
  Eigen::VectorXd y_, y_out_, y_new_, y_predicted_, psi_, f_, delta_, residual_, correction_, weights_;
  Eigen::MatrixXd differences_;       // n x 7: backward differences of y at the current h
  Eigen::MatrixXd dfdy_, newton_matrix_;
  DenseLu lu_;                        // the factors are in newton_matrix_
  bool factorized_ = false;           // false also after a singular Newton matrix
  int root_count_ = 0;
  Eigen::VectorXd g_out_, g_left_, g_right_, g_mid_, y_mid_;
  std::vector<bool> root_active_;     // a function zero at the restart stays out until it leaves zero
  std::vector<int> roots_found_;
  int inactive_roots_ = 0;           // of root_active_
  bool roots_reported_ = false;      // roots_found_ has nonzero entries
};

}  // namespace nnm
