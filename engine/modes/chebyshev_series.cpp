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

void ChebyshevMatrixSeries::evaluate(std::span<const double> t_s, Eigen::MatrixXd& values) const {
  // f(t) = sum_k c_k T_k(x), x = 2 t / T - 1, with T_k(x) from T_{k+1} = 2 x T_k - T_{k-1} (stable on [-1, 1]).
  const Eigen::Index points = static_cast<Eigen::Index>(t_s.size()), terms = coefficients_.cols();
  const Eigen::Index entries = coefficients_.rows();
  polynomials_.resize(points, terms);
  for (Eigen::Index i = 0; i < points; ++i) {
    const double x = 2.0 * t_s[i] / t_end_s_ - 1.0;
    polynomials_(i, 0) = 1.0;
    if (terms > 1) polynomials_(i, 1) = x;
    for (Eigen::Index k = 2; k < terms; ++k)
      polynomials_(i, k) = 2.0 * x * polynomials_(i, k - 1) - polynomials_(i, k - 2);
  }
  // values' columns (all points' entries) are the rows of polynomials_ times coefficients_ transposed, in row-major
  // terms the very same memory.
  values.resize(rows_, cols_ * points);
  multiply(polynomials_, Eigen::Map<const RowMatrix>(coefficients_.data(), terms, entries),
           Eigen::Map<RowMatrix>(values.data(), points, entries));
}

}  // namespace nnm
