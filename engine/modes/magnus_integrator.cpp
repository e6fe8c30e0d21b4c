#include "engine/modes/magnus_integrator.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/common/errors.hpp"

namespace nnm {

namespace {

// Parlett and Reinsch's balancing (Numer. Math. 13, 1969) by powers of 2, exact in floating point: the diagonal of D
// with D^-1 X D's off-diagonal row and column norms alike. On the variational equations' [[0, I h], [K h, ..]] it
// brings both blocks to about h omega, so the exponential's scaling and squaring needs a few squarings instead of
// log2(h omega^2).
// off_diagonal and d_inverse are workspace.
void balance(const RowMatrix& X, Eigen::VectorXd& d, RowMatrix& off_diagonal, Eigen::VectorXd& d_inverse) {
  const Eigen::Index n = X.rows();
  off_diagonal = X.cwiseAbs();
  off_diagonal.diagonal().setZero();
  d.setOnes(n);
  d_inverse.setOnes(n);
  for (bool changed = true; changed;) {
    changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double column = d(i) * off_diagonal.col(i).dot(d_inverse), row = off_diagonal.row(i).dot(d) / d(i);
      if (column == 0.0 || row == 0.0) continue;
      double f = 1.0;
      while (column * f * f < 0.5 * row) f *= 2.0;
      while (column * f * f > 2.0 * row) f *= 0.5;
      if (f != 1.0) d(i) *= f, d_inverse(i) = 1.0 / d(i), changed = true;
    }
  }
}

// D^-1 X D into out: rows scaled by 1/d_i, columns by d_j (powers of 2: exact), row by row (Eigen's product with
// two diagonal matrices walks a row-major matrix entry by entry).
void scale_similar(const Eigen::VectorXd& d_inverse, const RowMatrix& X, const Eigen::VectorXd& d, RowMatrix& out) {
  for (Eigen::Index i = 0; i < X.rows(); ++i) out.row(i) = d_inverse(i) * X.row(i).cwiseProduct(d.transpose());
}

// Hairer's step controller for an estimate that errs as h^5: safety 0.9, factors in [1/5, 4], no growth right after a
// rejection.
constexpr double kSafety = 0.9, kMinScale = 0.2, kMaxScale = 4.0;

}  // namespace

MagnusIntegrator::MagnusIntegrator(int dof, NodeJacobians node_jacobians, const std::atomic<bool>* cancel)
    : n_(dof), node_jacobians_(std::move(node_jacobians)), cancel_(cancel), exponential_(2 * dof), J_(dof, 6 * dof) {
  for (RowMatrix* m : {&S_, &a1_, &a2_, &a3_, &C1_, &X_, &Y_, &Omega_, &product_}) m->setZero(2 * dof, 2 * dof);
  balance_.resize(2 * dof);
  balance_inverse_.resize(2 * dof);
}

// [a1, Z] = a1 Z - Z a1 with a1 = [[0, h I], [G]]: a1 Z = [[h Z_bottom], [G Z]], Z a1 = [0, h Z_left] + Z_right G; the
// products skip Z's first zero_rows rows (a2's zero top block).
void MagnusIntegrator::commutator_with_a1(const RowMatrix& Z, Eigen::Index zero_rows, RowMatrix& out) const {
  const int n = n_;
  const Eigen::Index rows = 2 * n - zero_rows;
  const double h = a1_(0, n);
  const auto G = a1_.bottomRows(n);
  out.topRows(n) = h * Z.bottomRows(n);
  multiply(G.rightCols(rows), Z.bottomRows(rows), out.bottomRows(n));
  out.rightCols(n) -= h * Z.leftCols(n);
  multiply(Z.bottomRightCorner(rows, n), G, out.bottomRows(rows), -1.0, Accumulate::add);
}

double MagnusIntegrator::magnus_exponent(double t, double h) {
  // Nodes 1/2 -+ sqrt(15)/10 and 1/2; a_i = O(h^i), A's moments about the midpoint (Blanes, Casas and Ros 2000):
  // Omega_6 = a1 + a3/12 + [-20 a1 - a3 + C1, a2 + C2] / 240 with C1 = [a1, a2], C2 = -[a1, 2 a3 + C1] / 60, and
  // Omega_4 = a1 + a3/12 - C1/12. a1 = h A_2 = [[0, h I], [h J_2]]; a2 and a3, differences of A, have zero top blocks.
  const int n = n_;
  const double r15 = std::sqrt(15.0);
  node_jacobians_({t + (0.5 - r15 / 10.0) * h, t + 0.5 * h, t + (0.5 + r15 / 10.0) * h}, J_);
  const auto J1 = J_.leftCols(2 * n), J2 = J_.middleCols(2 * n, 2 * n), J3 = J_.rightCols(2 * n);
  a1_.topRightCorner(n, n).diagonal().setConstant(h);
  a1_.bottomRows(n) = h * J2;
  a2_.bottomRows(n) = (r15 * h / 3.0) * (J3 - J1);
  a3_.bottomRows(n) = (10.0 * h / 3.0) * (J3 - 2.0 * J2 + J1);
  commutator_with_a1(a2_, n, C1_);
  X_ = 2.0 * a3_ + C1_;
  commutator_with_a1(X_, 0, product_);
  Y_ = a2_ - product_ / 60.0;
  X_ = -20.0 * a1_ - a3_ + C1_;
  multiply(X_, Y_, product_, 1.0 / 240.0);
  multiply(Y_, X_, product_, -1.0 / 240.0, Accumulate::add);
  Omega_ = a1_ + a3_ / 12.0 + product_;
  balance(Omega_, balance_, Y_, balance_inverse_);
  X_ = product_ + C1_ / 12.0;
  scale_similar(balance_inverse_, X_, balance_, Y_);
  return Y_.cwiseAbs().maxCoeff();
}

const RowMatrix& MagnusIntegrator::fundamental_matrix(double t_end_s, double first_step_s, double tol) {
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
    scale_similar(balance_inverse_, Omega_, balance_, X_);
    exponential_.compute(X_, Y_);
    scale_similar(balance_, Y_, balance_inverse_, X_);
    multiply(X_, S_, product_);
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
