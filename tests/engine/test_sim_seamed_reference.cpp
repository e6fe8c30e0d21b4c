// The study's seamed ESP reference (its 4.2; engine/control/seamed_reference.hpp) against closed forms on a known
// periodic signal, q(t) = A sin(w t + phi) sampled at h with N h != T: the central difference of sin is exactly
// sin(w h)/h cos, so m differences inside give (sin(w h)/(w h))^m times the exact m-th derivative, and the seam jump is
// q(0) - q(N h). Then the one simulated period of a mode of the David-like arm against the mode's own Fourier series.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/control/seamed_reference.hpp"
#include "engine/sim/scenario_setup.hpp"
#include "engine/sim/study_reference.hpp"
#include "support/david_arm.hpp"

namespace nnm {
namespace {

constexpr double kPeriod_s = 0.1673;   // not a multiple of h: the samples stop short of T, as the study's did
constexpr double kStep_s = 1e-3;
const Eigen::Vector2d kAmplitude_rad(0.3, -0.7), kPhase_rad(0.4, 1.9);

double omega() { return 2.0 * std::numbers::pi / kPeriod_s; }

// d^m/dt^m of A sin(w t + phi).
Eigen::Vector2d exact(double t_s, int order) {
  const double w = omega();
  return (kAmplitude_rad.array() * std::pow(w, order) *
          (w * t_s + kPhase_rad.array() + order * std::numbers::pi / 2).sin()).matrix();
}

SeamedReference sine_reference() {
  const int steps = static_cast<int>(std::floor(kPeriod_s / kStep_s));
  Eigen::MatrixXd q(2, steps + 1);
  for (int j = 0; j <= steps; ++j) q.col(j) = exact(j * kStep_s, 0);
  return seamed_reference(q, kStep_s);
}

TEST(SeamedReference, InteriorDifferencesMatchTheClosedFormOfCentralDifferencesOfASine) {
  const SeamedReference reference = sine_reference();
  ASSERT_EQ(reference.steps(), 167);
  const double w = omega(), shrink = std::sin(w * kStep_s) / (w * kStep_s);
  for (int m = 1; m <= 4; ++m) {
    double worst = 0.0, fd_error = 0.0;
    for (int j = m; j <= reference.steps() - m; ++j) {
      const Eigen::Vector2d truth = exact(j * kStep_s, m);
      worst = std::max(worst, (reference.samples[m].col(j) - std::pow(shrink, m) * truth).cwiseAbs().maxCoeff());
      fd_error = std::max(fd_error, (reference.samples[m].col(j) - truth).cwiseAbs().maxCoeff());
    }
    const double scale = kAmplitude_rad.cwiseAbs().maxCoeff() * std::pow(w, m);
    // Rounding: eps q / h^m amplified by 2^m/2^m differences: 1e-16 * 1e12 = 1e-4 against scale 2.0e6 at m = 4.
    EXPECT_LT(worst, 1e-9 * scale) << "order " << m;
    // The truncation error itself is the closed form's m (w h)^2 / 6 (1.4e-3 relative at m = 1 here): not zero.
    EXPECT_NEAR(fd_error / scale, 1.0 - std::pow(shrink, m), 1e-6) << "order " << m;
  }
}

TEST(SeamedReference, JumpsAtEverySeamByTheSampledPeriodsShortfall) {
  const SeamedReference reference = sine_reference();
  const double end_s = reference.repeat_period_s();
  EXPECT_NEAR(end_s, 0.167, 1e-15);
  const Eigen::Vector2d jump = exact(0.0, 0) - exact(end_s, 0);
  EXPECT_LT((reference.seam_jump(0) - jump).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_GT(jump.cwiseAbs().maxCoeff(), 1e-3);  // a visible seam: w (T - N h) A = 0.013 rad
  Eigen::MatrixXd before(2, 5), after(2, 5);
  for (int repeat : {1, 3}) {
    reference.evaluate(repeat * end_s - 1e-9, 4, before);
    reference.evaluate(repeat * end_s + 1e-9, 4, after);
    for (int m = 0; m <= 4; ++m) {
      const double scale = std::pow(omega(), m);
      EXPECT_LT((after.col(m) - before.col(m) - reference.seam_jump(m)).cwiseAbs().maxCoeff(), 1e-5 * scale)
          << "repeat " << repeat << ", order " << m;
    }
  }
  // Between samples: linear, halfway is the mean of the neighbours, one period later the same.
  reference.evaluate(2 * end_s + 10.5 * kStep_s, 4, after);
  for (int m = 0; m <= 4; ++m)
    EXPECT_LT((after.col(m) - 0.5 * (reference.samples[m].col(10) + reference.samples[m].col(11))).cwiseAbs().maxCoeff(),
              1e-9 * std::pow(omega(), m));
}

TEST(SeamedReference, OneSimulatedPeriodFollowsTheModesFourierSeries) {
  const Robot& robot = test::david_arm();
  const Preset& preset = robot.preset("candidate 1");
  SimulationRequest request;
  request.setup.sigma_rad = preset.sigma_rad;
  request.setup.q_eq_rad = preset.q_eq_rad;
  request.controller.params = EspTrackingParams{};
  request.controller.target = ModeTarget{3, 1.0};
  const ModesResult modes = compute_needed_modes(robot, request, modes_needed(robot, request));
  const PreparedScenario scenario = prepare_scenario(robot, request, modes);
  const GeneratorPoint& mode = *scenario.target;
  const Eigen::MatrixXd q = simulate_one_period(*scenario.arm, scenario.equilibrium.theta_rad, mode, kStep_s);
  ASSERT_EQ(q.cols(), static_cast<int>(std::floor(mode.period_s / kStep_s)) + 1);
  double worst = 0.0;
  for (Eigen::Index j = 0; j < q.cols(); ++j)
    worst = std::max(worst, (q.col(j) - mode.fourier.derivative(j * kStep_s, 0)).cwiseAbs().maxCoeff());
  // RK4 at 0.25 ms and the Fourier fit (its error is recorded per point) each stay near 1e-8 rad on this 6 Hz mode.
  EXPECT_LT(worst, 1e-6 + mode.fourier_fit_error_rad) << "fit error " << mode.fourier_fit_error_rad;
  // A step longer than a quarter period is refused, naming the scenario field.
  EXPECT_THROW(simulate_one_period(*scenario.arm, scenario.equilibrium.theta_rad, mode, mode.period_s / 3), InputError);
}

}  // namespace
}  // namespace nnm
