// The Chebyshev series of the monodromy's A(t) against exact functions: a polynomial reproduced at its degree, an
// analytic function to the tolerance, blocks of very different scale each to its own tolerance, a constant exactly.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/common/errors.hpp"
#include "engine/modes/chebyshev_series.hpp"

namespace nnm {
namespace {

// A 1 x 2 function: [f(t), g(t)] as two blocks of one column.
ChebyshevMatrixSeries fitted(double (*f)(double), double (*g)(double), double t_end, double tol) {
  ChebyshevMatrixSeries series;
  series.fit(
      t_end,
      [&](double t, Eigen::MatrixXd& value) {
        value.resize(1, 2);
        value << f(t), g(t);
      },
      tol, 1);
  return series;
}

// The largest error of each block on 1001 points of [0, t_end].
Eigen::Array2d max_errors(const ChebyshevMatrixSeries& series, double (*f)(double), double (*g)(double), double t_end) {
  Eigen::Array2d worst = Eigen::Array2d::Zero();
  Eigen::MatrixXd value;
  for (int j = 0; j <= 1000; ++j) {
    const double t = t_end * j / 1000.0;
    series.evaluate(t, value);
    worst = worst.max(Eigen::Array2d(std::abs(value(0, 0) - f(t)), std::abs(value(0, 1) - g(t))));
  }
  return worst;
}

TEST(ChebyshevMatrixSeries, ReproducesACubicAndAConstantAtTheirDegree) {
  const auto cubic = [](double t) { return 2.0 - t + 3.0 * t * t - 0.5 * t * t * t; };
  const auto constant = [](double) { return 7.0; };
  const ChebyshevMatrixSeries series = fitted(cubic, constant, 2.0, 1e-12);
  EXPECT_EQ(series.degree(), 3);  // the coefficients past 3 are rounding, cut off
  EXPECT_LT(max_errors(series, cubic, constant, 2.0).maxCoeff(), 1e-13);  // values up to ~6: rounding
}

TEST(ChebyshevMatrixSeries, FollowsAnAnalyticFunctionToTheToleranceOfEachBlock) {
  // exp(sin(3 t)) varies by ~2.4 over [0, 2]; 1e5 cos(t) by 1.4e5: each to 1e-9 of its own variation (the geometric
  // decay puts the first neglected coefficients far below the last kept one: 1e-9 bounds the error).
  const auto slow = [](double t) { return std::exp(std::sin(3.0 * t)); };
  const auto large = [](double t) { return 1e5 * std::cos(t); };
  const ChebyshevMatrixSeries series = fitted(slow, large, 2.0, 1e-9);
  const Eigen::Array2d errors = max_errors(series, slow, large, 2.0);
  EXPECT_LT(errors(0), 1e-9 * 2.4);
  EXPECT_LT(errors(1), 1e-9 * 1.4e5);
  EXPECT_GT(series.degree(), 16);  // exp(sin(3 t)) needs more than the first degree
}

TEST(ChebyshevMatrixSeries, ANonSmoothFunctionIsAnError) {
  // |t - 1| converges as 1 / k^2: degree 512 gets nowhere near 1e-12 of its variation.
  const auto kink = [](double t) { return std::abs(t - 1.0); };
  const auto constant = [](double) { return 1.0; };
  EXPECT_THROW(fitted(kink, constant, 2.0, 1e-12), IntegrationError);
}

}  // namespace
}  // namespace nnm
