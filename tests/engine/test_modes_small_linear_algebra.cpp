// The monodromy's small linear algebra against Eigen, an independent implementation: the products of
// engine/modes/small_products and the exponential of engine/modes/matrix_exponential.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

#include "engine/common/errors.hpp"
#include "engine/modes/matrix_exponential.hpp"
#include "engine/modes/small_products.hpp"

namespace nnm {
namespace {

// multiply against Eigen's product, an independent implementation, on every shape class its blocking has (odd and
// even rows and columns, fewer than a block, inner blocks of a larger matrix), overwriting and adding.
TEST(SmallProducts, AgreeWithEigensProductOnEveryShape) {
  std::srand(7);
  for (const int rows : {1, 2, 3, 7, 14})
    for (const int depth : {1, 5, 14})
      for (const int cols : {1, 2, 3, 4, 5, 7, 14, 42}) {
        const RowMatrix X = RowMatrix::Random(rows, depth), Y = RowMatrix::Random(depth, cols);
        RowMatrix C = RowMatrix::Random(rows, cols);
        const RowMatrix expected = C + 0.5 * (X * Y);
        multiply(X, Y, C, 0.5, Accumulate::add);
        // A sum of depth products of entries in [-1, 1] errs by at most depth eps sum |x y| <= depth^2 eps in either
        // order of summation (Higham, Accuracy and Stability, 3.1): twice that between two orders, a few eps for C.
        const double bound = (2.0 * depth * depth + 4.0) * std::numeric_limits<double>::epsilon();
        EXPECT_LE((C - expected).cwiseAbs().maxCoeff(), bound) << rows << "x" << depth << "x" << cols;
        multiply(X, Y, C);
        EXPECT_LE((C - X * Y).cwiseAbs().maxCoeff(), bound) << rows << "x" << depth << "x" << cols;
      }
  // Blocks of a larger matrix (outer strides other than the width) in and out.
  const RowMatrix big = RowMatrix::Random(9, 9);
  RowMatrix out = RowMatrix::Zero(9, 9);
  multiply(big.block(1, 2, 5, 3), big.block(0, 4, 3, 5), out.block(2, 1, 5, 5));
  EXPECT_LE((out.block(2, 1, 5, 5) - big.block(1, 2, 5, 3) * big.block(0, 4, 3, 5)).cwiseAbs().maxCoeff(),
            22.0 * std::numeric_limits<double>::epsilon());  // depth 3, the bound above
  EXPECT_EQ(out.block(0, 0, 2, 9).cwiseAbs().maxCoeff(), 0.0);  // nothing written outside the block
  RowMatrix wrong(3, 3);
  EXPECT_THROW(multiply(RowMatrix::Ones(3, 2), RowMatrix::Ones(3, 3), wrong), std::invalid_argument);
}

TEST(MatrixExponential, AgreesWithEigensOnEveryPadeDegree) {
  // 1-norms in each of Higham's ranges (degrees 3, 5, 7, 9, 13 unscaled and scaled by 2^-3), 14 x 14 as the iiwa's
  // monodromy and 5 x 5 (odd: the products' last column). The same algorithm, its sums in another order: rounding
  // times exp's condition (about e^norm), 1e-14 of the largest entry at norm 20.
  for (const int dimension : {14, 5}) {
    MatrixExponential exponential(dimension);
    for (const double norm : {0.01, 0.2, 0.9, 2.0, 4.0, 20.0}) {
      Eigen::MatrixXd A = Eigen::MatrixXd::Random(dimension, dimension);
      A *= norm / A.cwiseAbs().colwise().sum().maxCoeff();
      RowMatrix result(dimension, dimension);
      exponential.compute(A, result);
      const Eigen::MatrixXd expected = A.exp();
      EXPECT_LT((result - expected).cwiseAbs().maxCoeff(), 1e-14 * expected.cwiseAbs().maxCoeff())
          << "dimension " << dimension << ", norm " << norm;
    }
  }
}

TEST(MatrixExponential, ANonFiniteMatrixIsAnError) {
  MatrixExponential exponential(4);
  RowMatrix A = RowMatrix::Identity(4, 4), result(4, 4);
  A(2, 1) = std::nan("");
  EXPECT_THROW(exponential.compute(A, result), IntegrationError);
  A(2, 1) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(exponential.compute(A, result), IntegrationError);
}

}  // namespace
}  // namespace nnm
