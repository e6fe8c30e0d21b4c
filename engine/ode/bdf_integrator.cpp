#include "engine/ode/bdf_integrator.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "engine/common/errors.hpp"

namespace nnm {
namespace {

constexpr int kMaxOrder = 5;
constexpr int kMaxNewtonIterations = 4;
constexpr int kMaxRootIterations = 100;
constexpr double kEps = std::numeric_limits<double>::epsilon();
// gamma_k = sum_{j <= k} 1/j: the leading coefficient of the BDF of order k.
constexpr double kGamma[kMaxOrder + 2] = {0.0, 1.0, 1.5, 11.0 / 6.0, 25.0 / 12.0, 137.0 / 60.0, 49.0 / 20.0};

// The local error at order k is 1/(k+1) times the (k+1)-th backward difference.
double error_constant(int k) { return 1.0 / (k + 1); }

// R(rho)(i, j) = prod_{m=1..i} (m - 1 - j rho) / m (i, j = 1..k); R(rho) R(1) moves backward differences to step rho h.
Eigen::MatrixXd difference_rescaling(int k, double rho) {
  Eigen::MatrixXd R(k, k);
  for (int j = 1; j <= k; ++j) {
    double product = 1.0;
    for (int i = 1; i <= k; ++i) {
      product *= (i - 1 - j * rho) / i;
      R(i - 1, j - 1) = product;
    }
  }
  return R;
}

std::string at_time(double t) {
  std::ostringstream out;
  out.precision(9);
  out << " (t = " << t << ")";
  return out.str();
}

}  // namespace

BdfIntegrator::BdfIntegrator(int size, Rhs rhs, Jacobian jacobian, const BdfOptions& options)
    : n_(size), rhs_(std::move(rhs)), jacobian_(std::move(jacobian)), options_(options), y_(size), y_out_(size),
      y_new_(size), y_predicted_(size), psi_(size), f_(size), delta_(size), residual_(size), correction_(size),
      weights_(size), differences_(size, kMaxOrder + 2), dfdy_(size, size), newton_matrix_(size, size), y_mid_(size) {
  if (size <= 0) throw std::invalid_argument("BdfIntegrator: the size must be positive");
  if (!(options.rtol > 0.0) || !(options.atol > 0.0) || !(options.max_step > 0.0))
    throw std::invalid_argument("BdfIntegrator: rtol, atol and max_step must be positive");
}

void BdfIntegrator::reset(double t0, ConstVectorRef y0) {
  if (y0.size() != n_) throw std::invalid_argument("BdfIntegrator::reset: y0 has the wrong size");
  t_ = t_out_ = t0;
  y_ = y_out_ = y0;
  k_ = k_next_ = 1;
  steps_ = 0;
  started_ = rate_known_ = roots_reported_ = false;
  std::fill(roots_found_.begin(), roots_found_.end(), 0);
}

void BdfIntegrator::set_roots(int count, RootFunctions g) {
  root_count_ = count;
  roots_ = std::move(g);
  for (Eigen::VectorXd* v : {&g_out_, &g_left_, &g_right_, &g_mid_}) v->setZero(count);
  root_active_.assign(count, false);
  roots_found_.assign(count, 0);
}

void BdfIntegrator::poll_interrupt() const {
  if (interrupted_ && interrupted_()) throw IntegrationInterrupted();
}

void BdfIntegrator::evaluate_rhs(double t, const Eigen::VectorXd& y, Eigen::VectorXd& f) {
  poll_interrupt();
  rhs_(t, y, f);
}

void BdfIntegrator::evaluate_roots(double t, const Eigen::VectorXd& y, Eigen::VectorXd& g) {
  poll_interrupt();
  roots_(t, y, g);
}

void BdfIntegrator::refresh_jacobian(double t, const Eigen::VectorXd& y) {
  poll_interrupt();
  jacobian_(t, y, dfdy_);
  jacobian_current_ = true;
}

bool BdfIntegrator::factorize() {
  gamma_factorized_ = h_ / kGamma[k_];
  newton_matrix_ = -gamma_factorized_ * dfdy_;
  newton_matrix_.diagonal().array() += 1.0;
  factorized_ = lu_.factorize(newton_matrix_);
  return factorized_;
}

// CVODE's error weights 1 / (rtol |y| + atol) at the step's start.
void BdfIntegrator::set_weights() {
  weights_ = (options_.rtol * y_.cwiseAbs().array() + options_.atol).inverse().matrix();
}

double BdfIntegrator::weighted_rms(const Eigen::VectorXd& v) const {
  return std::sqrt(v.cwiseProduct(weights_).squaredNorm() / n_);
}

void BdfIntegrator::rescale(double h_new) {
  const Eigen::MatrixXd RU = difference_rescaling(k_, h_new / h_) * difference_rescaling(k_, 1.0);
  differences_.leftCols(k_) = differences_.leftCols(k_) * RU;
  h_ = h_new;
  steps_at_this_h_ = 0;
}

// The first step after a reset: f, the Jacobian and the roots at the start, and ode15s' first step size
// (h |f / (|y| + atol / rtol)|_inf = 0.8 sqrt(rtol)), within the step bound and the stop time.
void BdfIntegrator::start() {
  if (!(t_stop_ > t_)) throw IntegrationError("BdfIntegrator: no time left before the stop time" + at_time(t_));
  set_weights();
  evaluate_rhs(t_, y_, f_);
  double rate = 0.0;
  for (int i = 0; i < n_; ++i)
    rate = std::max(rate, std::abs(f_(i)) / (std::abs(y_(i)) + options_.atol / options_.rtol));
  rate *= 1.25 / std::sqrt(options_.rtol);
  h_ = std::min(options_.max_step, t_stop_ - t_);
  if (h_ * rate > 1.0) h_ = 1.0 / rate;
  h_next_ = h_;
  steps_at_this_h_ = 0;
  differences_.setZero();
  differences_.col(0) = h_ * f_;
  refresh_jacobian(t_, y_);
  factorize();  // a singular matrix fails the first Newton iteration, which then shrinks the step
  if (root_count_ > 0) {
    evaluate_roots(t_, y_, g_out_);
    inactive_roots_ = 0;
    for (int i = 0; i < root_count_; ++i) {
      root_active_[i] = g_out_(i) != 0.0;
      inactive_roots_ += root_active_[i] ? 0 : 1;
    }
  }
  started_ = true;
}

BdfIntegrator::Stop BdfIntegrator::step() {
  if (t_out_ < t_) {
    // The rest of the step after a root: from just past it, where the functions that crossed have their new sign.
    const double t_left = t_out_ + 100.0 * kEps * (std::abs(t_) + h_);
    if (t_left < t_) {
      interpolate(t_left, y_mid_);
      evaluate_roots(t_left, y_mid_, g_left_);
      return look_for_root(t_left);
    }
    return reach_step_end();
  }
  if (!started_) start();
  const double t_left = t_;
  g_left_.swap(g_out_);  // look_for_root sets g_out_ anew
  take_step();
  if (root_count_ > 0) evaluate_roots(t_, y_, g_right_);
  return look_for_root(t_left);
}

BdfIntegrator::NewtonResult BdfIntegrator::newton(double t_new) {
  const double gamma = h_ / kGamma[k_];
  // CVODE's rule: the Newton matrix stays while gamma is within 30 % of the factorized one, the correction scaled by
  // 2 / (1 + gamma ratio).
  if ((!factorized_ || std::abs(gamma / gamma_factorized_ - 1.0) > 0.3) && !factorize()) return NewtonResult::failed;
  const double scale = 2.0 / (1.0 + gamma / gamma_factorized_);
  correction_.setZero();
  y_new_ = y_predicted_;
  const double small_norm = 100.0 * kEps * weighted_rms(y_new_);
  double norm_before = 0.0;
  for (int iteration = 1; iteration <= kMaxNewtonIterations; ++iteration) {
    evaluate_rhs(t_new, y_new_, f_);
    residual_ = gamma * f_ - (psi_ + correction_);
    delta_ = residual_;
    lu_.solve(newton_matrix_, delta_);
    if (scale != 1.0) delta_ *= scale;
    const double norm = weighted_rms(delta_);
    if (!std::isfinite(norm)) return NewtonResult::failed;
    correction_ += delta_;
    y_new_ = y_predicted_ + correction_;
    if (norm <= small_norm) return NewtonResult::converged;
    // ode15s' tests: the iteration error estimated from the rate, a tenth of the error test's bound when the rate is
    // an old one.
    if (iteration == 1) {
      if (rate_known_ && norm * rate_ / (1.0 - rate_) <= 0.05) return NewtonResult::converged;
    } else if (norm > 0.9 * norm_before) {
      return NewtonResult::failed;
    } else {
      rate_ = std::max(0.9 * rate_, norm / norm_before);
      rate_known_ = true;
      const double iteration_error = norm * rate_ / (1.0 - rate_);
      if (iteration_error <= 0.5) return NewtonResult::converged;
      if (iteration_error * std::pow(rate_, kMaxNewtonIterations - iteration) > 0.5) return NewtonResult::failed;
    }
    norm_before = norm;
  }
  return NewtonResult::failed;
}

void BdfIntegrator::take_step() {
  const double h_target = std::min(h_next_, t_stop_ - t_);
  if (!(h_target > 0.0)) throw IntegrationError("BdfIntegrator: no time left before the stop time" + at_time(t_));
  if (h_target != h_ || k_next_ != k_) {
    k_ = k_next_;
    rescale(h_target);
  }
  int error_failures = 0, convergence_failures = 0;  // the weights are y_'s since start() or accept()
  while (true) {
    const double h_min = 16.0 * kEps * std::abs(t_);
    const double t_new = t_ + h_ >= t_stop_ ? t_stop_ : t_ + h_;
    y_predicted_ = y_;
    psi_.setZero();
    for (int j = 1; j <= k_; ++j) {
      y_predicted_ += differences_.col(j - 1);
      psi_ += (kGamma[j] / kGamma[k_]) * differences_.col(j - 1);
    }
    if (newton(t_new) == NewtonResult::failed) {
      if (++convergence_failures > options_.max_convergence_failures)
        throw IntegrationError("the Newton iteration failed " + std::to_string(convergence_failures) +
                               " times in one step" + at_time(t_));
      if (!jacobian_current_ || (factorized_ && gamma_factorized_ != h_ / kGamma[k_])) {
        if (!jacobian_current_) refresh_jacobian(t_, y_);
        factorize();
        continue;
      }
      require_step_above(0.3 * h_, h_min);
      rescale(0.3 * h_);
      continue;
    }
    const double err = weighted_rms(correction_) * error_constant(k_);
    if (err <= 1.0) {
      accept(t_new, err);
      return;
    }
    if (++error_failures > options_.max_error_test_failures)
      throw IntegrationError("the error test failed " + std::to_string(error_failures) + " times in one step" +
                             at_time(t_));
    if (error_failures >= 3) {
      restart_at_order_one(0.1 * h_, h_min);
      continue;
    }
    // ode15s: the first failure shrinks h by the error's estimate (and tries one order lower), the second halves it.
    double h_new = 0.5 * h_;
    int k_new = k_;
    if (error_failures == 1) {
      h_new = h_ * std::max(0.1, 0.833 * std::pow(1.0 / err, 1.0 / (k_ + 1)));
      if (k_ > 1) {
        const double err_lower = weighted_rms(differences_.col(k_ - 1) + correction_) * error_constant(k_ - 1);
        const double h_lower = h_ * std::max(0.1, 0.769 * std::pow(1.0 / err_lower, 1.0 / k_));
        if (h_lower > h_new) {
          h_new = std::min(h_, h_lower);
          k_new = k_ - 1;
        }
      }
    }
    require_step_above(h_new, h_min);
    k_ = k_new;
    rescale(h_new);
  }
}

void BdfIntegrator::require_step_above(double h_new, double h_min) const {
  if (h_new < h_min) throw IntegrationError("the step size fell below rounding" + at_time(t_));
}

// CVODE's way past a jump in f (a step that keeps failing its error test): order 1 from a fresh f(t, y), the history
// dropped, h a tenth.
void BdfIntegrator::restart_at_order_one(double h_new, double h_min) {
  require_step_above(h_new, h_min);
  evaluate_rhs(t_, y_, f_);
  k_ = 1;
  h_ = h_new;
  steps_at_this_h_ = 0;
  differences_.setZero();
  differences_.col(0) = h_ * f_;
}

// The converged step: the correction is the (k+1)-th difference at t_new, from which the others follow.
void BdfIntegrator::accept(double t_new, double err) {
  differences_.col(k_ + 1) = correction_ - differences_.col(k_);
  differences_.col(k_) = correction_;
  for (int j = k_ - 1; j >= 0; --j) differences_.col(j) += differences_.col(j + 1);
  t_ = t_new;
  y_ = y_new_;
  ++steps_;
  jacobian_current_ = false;
  set_weights();
  choose_next_step(err);
}

// ode15s: after k + 2 steps at one h, the order (k - 1, k or k + 1) whose error estimate allows the longest step, if
// that step is longer than h.
void BdfIntegrator::choose_next_step(double err) {
  h_next_ = h_;
  k_next_ = k_;
  steps_at_this_h_ = std::min(steps_at_this_h_ + 1, kMaxOrder + 2);
  if (steps_at_this_h_ >= k_ + 2) {
    const auto step_for = [&](double error, int order, double bias) {
      const double factor = std::pow(bias * error, 1.0 / (order + 1));
      return factor > 0.1 ? h_ / factor : 10.0 * h_;
    };
    double h_best = step_for(err, k_, 6.0);
    int k_best = k_;
    if (k_ > 1) {
      const double h_lower = step_for(weighted_rms(differences_.col(k_ - 1)) * error_constant(k_ - 1), k_ - 1, 6.0);
      if (h_lower > h_best) {
        h_best = h_lower;
        k_best = k_ - 1;
      }
    }
    if (k_ < kMaxOrder) {
      const double h_higher = step_for(weighted_rms(differences_.col(k_ + 1)) * error_constant(k_ + 1), k_ + 1, 10.0);
      if (h_higher > h_best) {
        h_best = h_higher;
        k_best = k_ + 1;
      }
    }
    if (h_best > h_) {
      h_next_ = h_best;
      k_next_ = k_best;
    }
  }
  h_next_ = std::min(h_next_, options_.max_step);
}

void BdfIntegrator::interpolate(double t, VectorRef out) const {
  const double slack = 100.0 * kEps * (std::abs(t_) + h_);
  if (!started_ || t < t_ - h_ - slack || t > t_ + slack)
    throw std::invalid_argument("BdfIntegrator::interpolate: t is outside the last step" + at_time(t));
  const double s = (t - t_) / h_;
  out = y_;
  double coefficient = 1.0;
  for (int j = 1; j <= k_; ++j) {
    coefficient *= (s + j - 1) / j;
    out += coefficient * differences_.col(j - 1);
  }
}

// No root (left) in the step: the caller is at its end, where g_right_ holds the functions (evaluated anew after the
// next step, so swapped rather than copied).
BdfIntegrator::Stop BdfIntegrator::reach_step_end() {
  if (roots_reported_) std::fill(roots_found_.begin(), roots_found_.end(), 0);
  roots_reported_ = false;
  activate_roots();
  t_out_ = t_;
  y_out_ = y_;
  g_out_.swap(g_right_);
  return Stop::reached;
}

// Functions zero at the restart join the search once they are not zero at a step's end (g_right_).
void BdfIntegrator::activate_roots() {
  for (int i = 0; i < root_count_ && inactive_roots_ > 0; ++i)
    if (!root_active_[i] && g_right_(i) != 0.0) {
      root_active_[i] = true;
      --inactive_roots_;
    }
}

// The first root in (t_left, t_] of the functions that were nonzero at the last restart (CVODE's Illinois iteration on
// the dense output, to 100 eps (|t| + h)), g_left_ and g_right_ their values at the ends.
BdfIntegrator::Stop BdfIntegrator::look_for_root(double t_left) {
  bool any = false;
  for (int i = 0; i < root_count_ && !any; ++i) any = crossed(i, g_left_(i), g_right_(i));
  if (!any) return reach_step_end();
  if (roots_reported_) std::fill(roots_found_.begin(), roots_found_.end(), 0);
  const double tolerance = 100.0 * kEps * (std::abs(t_) + h_);
  double t_lo = t_left, t_hi = t_, alpha = 1.0;
  g_out_ = g_right_;  // g_out_ holds g at t_hi, g_left_ at t_lo
  int side_before = 0;
  for (int iteration = 0; iteration < kMaxRootIterations && t_hi - t_lo > tolerance; ++iteration) {
    double fraction = -1.0;
    for (int i = 0; i < root_count_; ++i)
      if (crossed(i, g_left_(i), g_out_(i)) && g_out_(i) != 0.0)
        fraction = std::max(fraction, g_out_(i) / (g_out_(i) - alpha * g_left_(i)));
    if (fraction < 0.0) break;  // every crossing function is zero at t_hi: the root is there
    double t_mid = t_hi - (t_hi - t_lo) * fraction;
    const double margin = 0.5 * tolerance;
    t_mid = std::clamp(t_mid, t_lo + margin, t_hi - margin);
    interpolate(t_mid, y_mid_);
    evaluate_roots(t_mid, y_mid_, g_mid_);
    bool in_left_part = false;
    for (int i = 0; i < root_count_; ++i) in_left_part = in_left_part || crossed(i, g_left_(i), g_mid_(i));
    const int side = in_left_part ? 1 : 2;
    if (in_left_part) {
      t_hi = t_mid;
      g_out_ = g_mid_;
    } else {
      t_lo = t_mid;
      g_left_ = g_mid_;
    }
    alpha = side == side_before ? (side == 2 ? 2.0 * alpha : 0.5 * alpha) : 1.0;
    side_before = side;
  }
  for (int i = 0; i < root_count_; ++i)
    if (crossed(i, g_left_(i), g_out_(i))) roots_found_[i] = g_out_(i) > g_left_(i) ? 1 : -1;
  roots_reported_ = true;
  activate_roots();
  t_out_ = t_hi;
  if (t_hi == t_) y_out_ = y_;
  else interpolate(t_hi, y_out_);
  return Stop::root;
}

}  // namespace nnm
