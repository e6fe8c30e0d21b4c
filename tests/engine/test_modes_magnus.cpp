// The Magnus integrator of the monodromy (issue 10) against an exact solution of a slowly varying, fast oscillating
// linear system (the shooter's monodromy against DOP853's columns: test_modes_iiwa).
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

#include "engine/common/errors.hpp"
#include "engine/modes/magnus_integrator.hpp"
#include "engine/modes/matrix_exponential.hpp"
#include "engine/modes/small_products.hpp"

namespace nnm {
namespace {

// A(t) = exp(t W) B exp(-t W) has S(t) = exp(t W) exp(t (B - W)) (then S' = W S + exp(t W) (B - W) exp(-t W) S =
// A S): B two damped oscillators, slow (2 rad/s) and fast (omega_fast), W a slow rotation (0.7 rad/s) of both q and v
// mixing them. A = [[0, I], [Q K Q^T, Q D Q^T]] (Q the rotation): the integrator's form, with both blocks of J full.
struct RotatingOscillators {
  explicit RotatingOscillators(double omega_fast_rad_s) {
    B.setZero();
    B(0, 2) = B(1, 3) = 1.0;
    B(2, 0) = -4.0;
    B(3, 1) = -omega_fast_rad_s * omega_fast_rad_s;
    B(2, 2) = -0.3;
    B(3, 3) = 0.1;
    W.setZero();
    W(0, 1) = W(2, 3) = 0.7;
    W(1, 0) = W(3, 2) = -0.7;
  }
  Eigen::Matrix4d A(double t) const { return (t * W).exp() * B * (-t * W).exp(); }
  Eigen::Matrix4d S(double t) const { return (t * W).exp() * (t * (B - W)).exp(); }
  // J = A's bottom rows at the three nodes, side by side.
  MagnusIntegrator::NodeJacobians node_jacobians() const {
    return [this](const std::array<double, 3>& t_s, Eigen::MatrixXd& J) {
      for (int i = 0; i < 3; ++i) J.middleCols(4 * i, 4) = A(t_s[i]).bottomRows(2);
    };
  }
  Eigen::Matrix4d B, W;
};

TEST(MagnusIntegrator, TheTestSystemHasTheIntegratorsForm) {
  const RotatingOscillators system(30.0);
  Eigen::Matrix<double, 2, 4> top;
  top << 0, 0, 1, 0, 0, 0, 0, 1;
  for (const double t : {0.4, 1.5}) {
    const Eigen::Matrix4d A = system.A(t);
    EXPECT_LT((A.topRows(2) - top).cwiseAbs().maxCoeff(), 1e-15);
    // Q D Q^T: the velocity block couples both oscillators.
    EXPECT_GT(std::abs(A(2, 3)), 1e-3);
  }
}

TEST(MagnusIntegrator, FollowsAFastOscillationOnSlowlyRotatingCoefficients) {
  const double t_end_s = 1.5;
  for (const double omega_fast : {30.0, 300.0}) {
    const RotatingOscillators system(omega_fast);
    MagnusIntegrator magnus(2, system.node_jacobians());
    const Eigen::Matrix4d exact = system.S(t_end_s);
    const Eigen::MatrixXd S = magnus.fundamental_matrix(t_end_s, 0.1, 1e-9);
    std::printf("[ magnus ] omega_fast %.0f rad/s: %ld steps, error %.1e (|S| %.1e)\n", omega_fast, magnus.steps(),
                (S - exact).cwiseAbs().maxCoeff(), exact.cwiseAbs().maxCoeff());
    // Local errors within 1e-9 in the balanced entries over up to a few thousand steps; the fast block's velocity
    // entries are omega times larger: 1e-7 omega bounds the global error of every entry.
    EXPECT_LT((S - exact).cwiseAbs().maxCoeff(), 1e-7 * omega_fast);
  }
}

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

TEST(MagnusIntegrator, ASetCancelFlagInterruptsAndAHopelessStepIsAnError) {
  const RotatingOscillators system(300.0);
  std::atomic<bool> cancel{true};
  MagnusIntegrator cancelled(2, system.node_jacobians(), &cancel);
  EXPECT_THROW(cancelled.fundamental_matrix(1.5, 0.1, 1e-9), IntegrationInterrupted);
  // A non-finite A rejects every step until the step size falls below rounding.
  MagnusIntegrator broken(2, [](const std::array<double, 3>&, Eigen::MatrixXd& J) { J.setConstant(std::nan("")); });
  EXPECT_THROW(broken.fundamental_matrix(1.5, 0.1, 1e-9), IntegrationError);
}

}  // namespace
}  // namespace nnm
