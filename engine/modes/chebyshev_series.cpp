#include "engine/modes/chebyshev_series.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "engine/common/errors.hpp"

namespace nnm {

namespace {

// Coefficients below this of a block's largest are rounding: 100 times double's epsilon, for values computed
// through a few factorisations (the dynamics' derivatives).
constexpr double kRounding = 1e-14;

}  // namespace

void ChebyshevMatrixSeries::sample(const Sample& f, int m, int j) {
  const double t = 0.5 * t_end_s_ * (1.0 + std::cos(std::numbers::pi * j / m));
  f(t, value_work_);
  values_.col(j) = Eigen::Map<const Eigen::VectorXd>(value_work_.data(), value_work_.size());
}

void ChebyshevMatrixSeries::transform(int m) {
  // c_k = (2 / m) sum_j'' f_j cos(pi j k / m), the first and last terms of the sum and c_0, c_m halved.
  Eigen::MatrixXd cosines(m + 1, m + 1);
  for (int j = 0; j <= m; ++j)
    for (int k = 0; k <= m; ++k)
      cosines(j, k) = (2.0 / m) * ((j == 0 || j == m) ? 0.5 : 1.0) * ((k == 0 || k == m) ? 0.5 : 1.0) *
                      std::cos(std::numbers::pi * ((static_cast<long>(j) * k) % (2 * m)) / m);
  coefficients_.noalias() = values_ * cosines;
}

int ChebyshevMatrixSeries::needed_degree(double tol, Eigen::Index block_cols) const {
  // Per block: the last coefficient above tol of the block's variation (its largest coefficient but c_0), or above
  // the rounding of its values (a constant block's variation is rounding).
  const Eigen::Index m = coefficients_.cols() - 1, block = rows_ * block_cols;
  int needed = 0;
  for (Eigen::Index start = 0; start < coefficients_.rows(); start += block) {
    const Eigen::VectorXd largest = coefficients_.middleRows(start, block).cwiseAbs().colwise().maxCoeff();
    const double negligible = std::max(tol * largest.tail(m).maxCoeff(), kRounding * largest.maxCoeff());
    int k = static_cast<int>(m);
    while (k > 0 && largest(k) <= negligible) --k;
    needed = std::max(needed, k);
  }
  return needed;
}

void ChebyshevMatrixSeries::fit(double t_end_s, const Sample& f, double tol, Eigen::Index block_cols, int first_degree,
                                int max_degree) {
  t_end_s_ = t_end_s;
  f(0.0, value_work_);
  rows_ = value_work_.rows();
  cols_ = value_work_.cols();
  int m = first_degree;
  values_.resize(rows_ * cols_, m + 1);
  for (int j = 0; j <= m; ++j) sample(f, m, j);
  // Converged when the last three coefficients are below the tolerance; then the ones below it are cut off.
  for (transform(m); needed_degree(tol, block_cols) > m - 3; transform(m)) {
    if (2 * m > max_degree)
      throw IntegrationError("Chebyshev series: degree " + std::to_string(max_degree) + " does not reach the tolerance");
    // Degree 2m's even points are degree m's.
    Eigen::MatrixXd nested(rows_ * cols_, 2 * m + 1);
    for (int j = 0; j <= m; ++j) nested.col(2 * j) = values_.col(j);
    values_.swap(nested);
    m *= 2;
    for (int j = 1; j < m; j += 2) sample(f, m, j);
  }
  coefficients_.conservativeResize(Eigen::NoChange, needed_degree(tol, block_cols) + 1);
}

void ChebyshevMatrixSeries::evaluate(double t_s, Eigen::MatrixXd& value) const {
  // Clenshaw: b_k = c_k + 2 x b_{k+1} - b_{k+2}, f = c_0 + x b_1 - b_2, x = 2 t / T - 1; plain loops over the entries
  // (vectorised), the three b's rotating by pointer.
  const double x = 2.0 * t_s / t_end_s_ - 1.0, two_x = 2.0 * x;
  const Eigen::Index entries = coefficients_.rows();
  b0_.setZero(entries);
  b1_.setZero(entries);
  b2_.resize(entries);
  double *b0 = b0_.data(), *b1 = b1_.data(), *b2 = b2_.data();  // b_{k}, b_{k+1}, b_{k+2} after each rotation
  for (int k = degree(); k >= 1; --k) {
    std::swap(b2, b1);  // b_{k+2} <- b_{k+1}
    std::swap(b1, b0);  // b_{k+1} <- b_k; b0 now free
    const double* c = coefficients_.col(k).data();
    for (Eigen::Index e = 0; e < entries; ++e) b0[e] = c[e] + two_x * b1[e] - b2[e];
  }
  value.resize(rows_, cols_);
  const double* c = coefficients_.col(0).data();
  double* out = value.data();
  for (Eigen::Index e = 0; e < entries; ++e) out[e] = c[e] + x * b0[e] - b1[e];
}

}  // namespace nnm
