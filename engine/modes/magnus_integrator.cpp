#include "engine/modes/magnus_integrator.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

#include "engine/common/errors.hpp"

namespace nnm {

namespace {

// [X, Y] = X Y - Y X into out.
void commutator(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y, Eigen::MatrixXd& out) {
  out.noalias() = X * Y;
  out.noalias() -= Y * X;
}

// Parlett and Reinsch's balancing (Numer. Math. 13, 1969) by powers of 2, exact in floating point: the diagonal of D
// with D^-1 X D's off-diagonal row and column norms alike. On the variational equations' [[0, I h], [K h, ..]] it
// brings both blocks to about h omega, so the exponential's scaling and squaring needs a few squarings instead of
// log2(h omega^2).
void balance(const Eigen::MatrixXd& X, Eigen::VectorXd& d) {
  const Eigen::Index n = X.rows();
  d.setOnes(n);
  for (bool changed = true; changed;) {
    changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      double column = 0.0, row = 0.0;
      for (Eigen::Index j = 0; j < n; ++j)
        if (j != i) column += std::abs(X(j, i) * d(i) / d(j)), row += std::abs(X(i, j) * d(j) / d(i));
      if (column == 0.0 || row == 0.0) continue;
      double f = 1.0;
      while (column * f * f < 0.5 * row) f *= 2.0;
      while (column * f * f > 2.0 * row) f *= 0.5;
      if (f != 1.0) d(i) *= f, changed = true;
    }
  }
}

// Hairer's step controller for an estimate that errs as h^5: safety 0.9, factors in [1/5, 4], no growth right after a
// rejection.
constexpr double kSafety = 0.9, kMinScale = 0.2, kMaxScale = 4.0;

}  // namespace

MagnusIntegrator::MagnusIntegrator(int dimension, SystemMatrix system_matrix, const std::atomic<bool>* cancel)
    : system_matrix_(std::move(system_matrix)), cancel_(cancel) {
  for (Eigen::MatrixXd* m : {&S_, &A1_, &A2_, &A3_, &a1_, &a2_, &a3_, &C1_, &X_, &Y_, &Omega_, &product_})
    m->resize(dimension, dimension);
  balance_.resize(dimension);
}

double MagnusIntegrator::magnus_exponent(double t, double h) {
  // Nodes 1/2 -+ sqrt(15)/10 and 1/2; a_i = O(h^i), A's moments about the midpoint (Blanes, Casas and Ros 2000):
  // Omega_6 = a1 + a3/12 + [-20 a1 - a3 + C1, a2 + C2] / 240 with C1 = [a1, a2], C2 = -[a1, 2 a3 + C1] / 60, and
  // Omega_4 = a1 + a3/12 - C1/12.
  const double r15 = std::sqrt(15.0);
  system_matrix_(t + (0.5 - r15 / 10.0) * h, A1_);
  system_matrix_(t + 0.5 * h, A2_);
  system_matrix_(t + (0.5 + r15 / 10.0) * h, A3_);
  a1_ = h * A2_;
  a2_ = (r15 * h / 3.0) * (A3_ - A1_);
  a3_ = (10.0 * h / 3.0) * (A3_ - 2.0 * A2_ + A1_);
  commutator(a1_, a2_, C1_);
  X_ = 2.0 * a3_ + C1_;
  commutator(a1_, X_, product_);
  Y_ = a2_ - product_ / 60.0;
  X_ = -20.0 * a1_ - a3_ + C1_;
  commutator(X_, Y_, product_);
  Omega_ = a1_ + a3_ / 12.0 + product_ / 240.0;
  balance(Omega_, balance_);
  X_ = balance_.cwiseInverse().asDiagonal() * (product_ / 240.0 + C1_ / 12.0) * balance_.asDiagonal();
  return X_.cwiseAbs().maxCoeff();
}

const Eigen::MatrixXd& MagnusIntegrator::fundamental_matrix(double t_end_s, double first_step_s, double tol) {
  S_.setIdentity();
  steps_ = 0;
  double t = 0.0, h = std::min(first_step_s, t_end_s);
  bool rejected = false;
  while (t < t_end_s) {
    if (cancel_ && cancel_->load(std::memory_order_relaxed)) throw IntegrationInterrupted();
    if (steps_ >= max_steps) throw IntegrationError("Magnus: more than " + std::to_string(max_steps) + " steps");
    const bool last = t + 1.01 * h >= t_end_s;
    if (last) h = t_end_s - t;
    if (!(h > 1e-14 * t_end_s))
      throw IntegrationError("Magnus: step size fell below rounding at t = " + std::to_string(t));
    const double error = magnus_exponent(t, h) / tol;
    if (!(error <= 1.0)) {
      h *= std::isfinite(error) ? std::max(kSafety * std::pow(error, -0.2), kMinScale) : kMinScale;
      rejected = true;
      continue;
    }
    // exp(Omega) = D exp(D^-1 Omega D) D^-1, the balanced exponential.
    X_ = balance_.cwiseInverse().asDiagonal() * Omega_ * balance_.asDiagonal();
    Y_ = X_.exp();
    X_ = balance_.asDiagonal() * Y_ * balance_.cwiseInverse().asDiagonal();
    product_.noalias() = X_ * S_;
    S_.swap(product_);
    t = last ? t_end_s : t + h;
    ++steps_;
    const double factor =
        error == 0.0 ? kMaxScale : std::clamp(kSafety * std::pow(error, -0.2), kMinScale, kMaxScale);
    h *= rejected ? std::min(factor, 1.0) : factor;
    rejected = false;
  }
  return S_;
}

}  // namespace nnm
