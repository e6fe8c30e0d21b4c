#include "engine/common/dense_lu.hpp"

#include <cmath>
#include <utility>

#include "engine/common/loop_hints.hpp"

namespace nnm {

// Right-looking elimination, the pivot the first entry of largest magnitude in the column (as Eigen's PartialPivLU and
// LAPACK's getrf choose); the column updates read one column and write another (ivdep).
bool DenseLu::factorize(Eigen::Ref<Eigen::MatrixXd> lu) {
  const Eigen::Index n = lu.rows();
  pivot_.resize(static_cast<std::size_t>(n));
  for (Eigen::Index k = 0; k < n; ++k) {
    Eigen::Index p = k;
    for (Eigen::Index i = k + 1; i < n; ++i)
      if (std::abs(lu(i, k)) > std::abs(lu(p, k))) p = i;
    pivot_[static_cast<std::size_t>(k)] = p;
    if (lu(p, k) == 0.0) return false;
    if (p != k) lu.row(k).swap(lu.row(p));
    double* column_k = lu.col(k).data();
    const double pivot = column_k[k];
    NNM_INDEPENDENT_ITERATIONS
    for (Eigen::Index i = k + 1; i < n; ++i) column_k[i] /= pivot;
    for (Eigen::Index j = k + 1; j < n; ++j) {
      double* column_j = lu.col(j).data();
      const double u_kj = column_j[k];
      NNM_INDEPENDENT_ITERATIONS
      for (Eigen::Index i = k + 1; i < n; ++i) column_j[i] -= column_k[i] * u_kj;
    }
  }
  return true;
}

// b := P b, then L y = b and U x = y by columns, in place.
void DenseLu::solve(const Eigen::Ref<const Eigen::MatrixXd>& lu, Eigen::Ref<Eigen::VectorXd> b) const {
  const Eigen::Index n = lu.rows();
  double* y = b.data();
  for (Eigen::Index k = 0; k < n; ++k) std::swap(y[k], y[pivot_[static_cast<std::size_t>(k)]]);
  for (Eigen::Index j = 0; j < n; ++j) {
    const double* column = lu.col(j).data();
    const double y_j = y[j];
    NNM_INDEPENDENT_ITERATIONS
    for (Eigen::Index i = j + 1; i < n; ++i) y[i] -= column[i] * y_j;
  }
  for (Eigen::Index j = n - 1; j >= 0; --j) {
    const double* column = lu.col(j).data();
    y[j] /= column[j];
    const double y_j = y[j];
    NNM_INDEPENDENT_ITERATIONS
    for (Eigen::Index i = 0; i < j; ++i) y[i] -= column[i] * y_j;
  }
}

}  // namespace nnm
