#pragma once
// A matrix-valued function of t on [0, T] as a Chebyshev series (Trefethen, Approximation Theory and Approximation
// Practice, 2013, ch. 3 and 8): sampled at the Chebyshev points t_j = T (1 + cos(pi j / m)) / 2, the degree m doubled
// (the points nest: each doubling samples the new half only) until the last coefficients of each column block fall
// below tol of that block's variation, then evaluated anywhere as sum_k c_k T_k at a fraction of a sample's
// cost. For an analytic function (the variational equations' A along an orbit) the coefficients decay geometrically.
#include <Eigen/Core>
#include <functional>
#include <span>

#include "engine/modes/small_products.hpp"

namespace nnm {

class ChebyshevMatrixSeries {
 public:
  // The function's value at t (rows x cols, the size fixed by the first call).
  using Sample = std::function<void(double t_s, Eigen::MatrixXd& value)>;

  // Fits f on [0, t_end] from degree first_degree on; the tail test runs on blocks of block_cols columns each (blocks
  // of different scale: one block's variation must not hide another's error). Throws IntegrationError when
  // max_degree does not reach tol.
  void fit(double t_end_s, const Sample& f, double tol, Eigen::Index block_cols, int first_degree = 16,
           int max_degree = 512);
  // f at each t in [0, t_end] side by side, [f(t_0), f(t_1), ..]: rows x (cols t_s.size()); the points share each
  // coefficient's load (a product of the coefficients and the points' Chebyshev polynomials).
  void evaluate(std::span<const double> t_s, Eigen::MatrixXd& values) const;
  void evaluate(double t_s, Eigen::MatrixXd& value) const { evaluate(std::span<const double>(&t_s, 1), value); }
  int degree() const { return static_cast<int>(coefficients_.cols()) - 1; }

 private:
  void sample(const Sample& f, int m, int j);  // values_ column j: f at degree m's point j
  void transform(int m);                                   // coefficients_ from values_
  int needed_degree(double tol, Eigen::Index block_cols) const;  // of coefficients_, for tol in every block

  double t_end_s_ = 0.0;
  Eigen::Index rows_ = 0, cols_ = 0;
  Eigen::MatrixXd values_;        // (rows cols) x (m + 1): column j the value at t_j, column-major
  Eigen::MatrixXd coefficients_;  // (rows cols) x (m + 1)
  Eigen::MatrixXd value_work_;
  mutable RowMatrix polynomials_;  // T_k(x_i) at the points evaluated: points x (m + 1)
};

}  // namespace nnm
