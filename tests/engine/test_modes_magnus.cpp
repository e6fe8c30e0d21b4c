// The Magnus integrator of the monodromy (issue 10) against an exact solution of a slowly varying, fast oscillating
// linear system (the shooter's monodromy against DOP853's columns: test_modes_iiwa).
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <unsupported/Eigen/MatrixFunctions>

#include "engine/common/errors.hpp"
#include "engine/modes/magnus_integrator.hpp"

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
