// The shooter's integrator (DOP853) against exact solutions: the harmonic oscillator's flow and fundamental matrix, its
// dense output between steps, the order its step counts show, and its failures.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <numbers>

#include "engine/common/errors.hpp"
#include "engine/modes/dormand_prince_853.hpp"

namespace nnm {
namespace {

constexpr double kOmega_rad_s = 3.0;

// x'' = -omega^2 x as (x, v), with the variational columns S' = [[0, 1], [-omega^2, 0]] S.
DormandPrince853 oscillator(int columns, const std::atomic<bool>* cancel = nullptr) {
  const auto flow = [](const Eigen::MatrixXd& Y, Eigen::MatrixXd& dY) {
    dY.row(0) = Y.row(1);
    dY.row(1) = -kOmega_rad_s * kOmega_rad_s * Y.row(0);
  };
  return DormandPrince853(
      2, columns, flow,
      [flow](const Eigen::VectorXd& y, Eigen::VectorXd& dy) {
        Eigen::MatrixXd dY(2, 1);
        flow(y, dY);
        dy = dY.col(0);
      },
      cancel);
}

Eigen::Vector2d exact_state(double t) {  // from (1, 0)
  return {std::cos(kOmega_rad_s * t), -kOmega_rad_s * std::sin(kOmega_rad_s * t)};
}

DormandPrinceTolerances tolerances(double tol) {
  DormandPrinceTolerances t;
  t.rtol = tol;
  t.atol = Eigen::Vector2d::Constant(tol);
  return t;
}

Eigen::MatrixXd start(int columns) {
  Eigen::MatrixXd Y0 = Eigen::MatrixXd::Zero(2, columns);
  Y0(0, 0) = 1.0;
  if (columns > 1) Y0.rightCols(2).setIdentity();
  return Y0;
}

TEST(DormandPrince853, FollowsTheOscillatorAndItsFundamentalMatrix) {
  DormandPrince853 integrator = oscillator(3);
  const double t_end = 3.0 * 2.0 * std::numbers::pi / kOmega_rad_s;  // three periods
  Eigen::VectorXd times = Eigen::VectorXd::LinSpaced(40, t_end / 40, t_end);
  Eigen::MatrixXd outputs;
  DormandPrinceTolerances tol = tolerances(1e-12);
  tol.sensitivity_tol = 1e-12;
  integrator.integrate(start(3), t_end, tol, times, outputs);
  // Local errors of 1e-12 over ~100 steps, amplitudes 1 and omega = 3: 1e-10 bounds the global error.
  EXPECT_LT((integrator.state().col(0) - exact_state(t_end)).cwiseAbs().maxCoeff(), 1e-10);
  Eigen::Matrix2d fundamental;
  const double c = std::cos(kOmega_rad_s * t_end), s = std::sin(kOmega_rad_s * t_end);
  fundamental << c, s / kOmega_rad_s, -kOmega_rad_s * s, c;
  EXPECT_LT((integrator.state().rightCols(2) - fundamental).cwiseAbs().maxCoeff(), 1e-10);
  // The order-7 interpolant between steps is as good as the steps themselves, and the last output is the end state.
  for (Eigen::Index j = 0; j < times.size(); ++j)
    EXPECT_LT((outputs.col(j) - exact_state(times(j))).cwiseAbs().maxCoeff(), 1e-10) << "t = " << times(j);
  EXPECT_TRUE(outputs.col(times.size() - 1) == integrator.state().col(0));
}

TEST(DormandPrince853, ItsDenseTrajectoryHoldsTheStateEverywhereAndChangesNoStep) {
  DormandPrince853 integrator = oscillator(1);
  const double t_end = 3.0 * 2.0 * std::numbers::pi / kOmega_rad_s;
  const Eigen::VectorXd end(Eigen::VectorXd::Constant(1, t_end));
  Eigen::MatrixXd outputs, outputs_with_trajectory;
  integrator.integrate(start(1), t_end, tolerances(1e-12), end, outputs);
  const long steps = integrator.steps();
  DenseTrajectory trajectory;
  integrator.integrate(start(1), t_end, tolerances(1e-12), end, outputs_with_trajectory, &trajectory);
  EXPECT_EQ(integrator.steps(), steps);
  EXPECT_TRUE(outputs_with_trajectory == outputs);  // recording the interpolants changes no number
  // As the outputs between steps: 1e-10 bounds the global error, at any t and at both ends.
  Eigen::Vector2d y;
  for (double t = 0.0; t <= t_end; t += t_end / 97.0) {
    trajectory.state(t, y);
    EXPECT_LT((y - exact_state(t)).cwiseAbs().maxCoeff(), 1e-10) << "t = " << t;
  }
  trajectory.state(t_end, y);
  EXPECT_LT((y - exact_state(t_end)).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(DormandPrince853, StepCountsShowOrderEight) {
  // A method of order p needs tol^(-1 / (p + 1)) steps: 10^(4 / 9) = 2.8 times as many at 1e-12 as at 1e-8 for p = 8.
  // A wrong coefficient drops the order to 4 or less (10^(4 / 5) = 6.3 and more); 4 separates the two.
  DormandPrince853 integrator = oscillator(1);
  const double t_end = 10.0;
  Eigen::MatrixXd outputs;
  integrator.integrate(start(1), t_end, tolerances(1e-8), Eigen::VectorXd(), outputs);
  const long loose = integrator.steps();
  integrator.integrate(start(1), t_end, tolerances(1e-12), Eigen::VectorXd(), outputs);
  const long tight = integrator.steps();
  EXPECT_GT(tight, loose);
  EXPECT_LT(static_cast<double>(tight) / loose, 4.0) << loose << " -> " << tight << " steps";
  // The interpolant at tolerance 1e-8, halfway between outputs of a coarse run: order 7, so within 1e-6.
  const Eigen::VectorXd times = Eigen::VectorXd::LinSpaced(101, 0.05, t_end);
  integrator.integrate(start(1), t_end, tolerances(1e-8), times, outputs);
  for (Eigen::Index j = 0; j < times.size(); ++j)
    EXPECT_LT((outputs.col(j) - exact_state(times(j))).cwiseAbs().maxCoeff(), 1e-6) << "t = " << times(j);
}

TEST(DormandPrince853, SensitivitiesOutsideTheErrorTestTakeThePlainSteps) {
  DormandPrince853 plain = oscillator(1), with_sensitivities = oscillator(3);
  Eigen::MatrixXd outputs;
  plain.integrate(start(1), 5.0, tolerances(1e-10), Eigen::VectorXd(), outputs);
  with_sensitivities.integrate(start(3), 5.0, tolerances(1e-10), Eigen::VectorXd(), outputs);
  EXPECT_EQ(plain.steps(), with_sensitivities.steps());
  EXPECT_TRUE(plain.state().col(0) == with_sensitivities.state().col(0));
}

TEST(DormandPrince853, ABlowUpOrANonFiniteStateIsAnErrorAndCancellingInterrupts) {
  // y' = y^2 from 1 reaches infinity at t = 1.
  const auto blow_up = [](const Eigen::MatrixXd& Y, Eigen::MatrixXd& dY) { dY = Y.array().square(); };
  DormandPrince853 integrator(
      1, 1, blow_up, [](const Eigen::VectorXd& y, Eigen::VectorXd& dy) { dy = y.array().square(); });
  DormandPrinceTolerances tol;
  tol.atol = Eigen::VectorXd::Constant(1, 1e-12);
  Eigen::MatrixXd outputs;
  EXPECT_THROW(integrator.integrate(Eigen::MatrixXd::Ones(1, 1), 2.0, tol, Eigen::VectorXd(), outputs),
               IntegrationError);
  const auto nan = [](const Eigen::MatrixXd& Y, Eigen::MatrixXd& dY) { dY.setConstant(Y(0, 0) > 0.5 ? NAN : 1.0); };
  DormandPrince853 failing(1, 1, nan, [](const Eigen::VectorXd&, Eigen::VectorXd& dy) { dy.setConstant(1.0); });
  EXPECT_THROW(failing.integrate(Eigen::MatrixXd::Zero(1, 1), 2.0, tol, Eigen::VectorXd(), outputs), IntegrationError);
  std::atomic<bool> cancel{true};
  DormandPrince853 cancelled = oscillator(1, &cancel);
  EXPECT_THROW(cancelled.integrate(start(1), 1.0, tolerances(1e-10), Eigen::VectorXd(), outputs),
               IntegrationInterrupted);
}

}  // namespace
}  // namespace nnm
