// The simulation's BDF integrator (engine/ode) against exact solutions (a stiff oscillating linear system, an
// oscillator's zeros) and against CVODE's BDF (engine/sundials), an independent implementation, on the David-like arm's
// Energy Pumping loop.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/common/errors.hpp"
#include "engine/common/number_text.hpp"
#include "engine/ode/bdf_integrator.hpp"
#include "engine/sundials/context.hpp"
#include "engine/sundials/cvode.hpp"
#include "support/closed_loop_runs.hpp"

namespace nnm {
namespace {

using ConstVectorRef = BdfIntegrator::ConstVectorRef;
using VectorRef = BdfIntegrator::VectorRef;

// y' = A y with eigenvalues -1, -1000 and -0.5 +- 30i: stiff and oscillating, y(t) in closed form from (1, 1, 1, 0).
Eigen::Matrix4d stiff_oscillating_matrix() {
  Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
  A(0, 0) = -1.0;
  A(1, 1) = -1000.0;
  A.block<2, 2>(2, 2) << -0.5, 30.0, -30.0, -0.5;
  return A;
}

Eigen::Vector4d stiff_oscillating_solution(double t) {
  const double decay = std::exp(-0.5 * t);
  return {std::exp(-t), std::exp(-1000.0 * t), decay * std::cos(30.0 * t), -decay * std::sin(30.0 * t)};
}

BdfIntegrator linear_integrator(const Eigen::Matrix4d& A, double rtol, double atol) {
  BdfOptions options;
  options.rtol = rtol;
  options.atol = atol;
  return BdfIntegrator(
      4, [A](double, ConstVectorRef y, VectorRef ydot) { ydot = A * y; },
      [A](double, ConstVectorRef, Eigen::Ref<Eigen::MatrixXd> J) { J = A; }, options);
}

// The largest error over [0, 5] at four points of each step (the last one its end, the others from the dense output).
template <class Integrator, class Step, class Interpolate>
double largest_error(Integrator& integrator, Step step, Interpolate interpolate) {
  double worst = 0.0, t_before = 0.0;
  Eigen::VectorXd y(4);
  while (integrator.time() < 5.0) {
    step();
    for (int j = 1; j <= 4; ++j) {
      const double t = t_before + (integrator.time() - t_before) * j / 4.0;
      interpolate(t, y);
      worst = std::max(worst, (y - stiff_oscillating_solution(t)).lpNorm<Eigen::Infinity>());
    }
    t_before = integrator.time();
  }
  return worst;
}

double bdf_error(double rtol, long& steps) {
  BdfIntegrator integrator = linear_integrator(stiff_oscillating_matrix(), rtol, 1e-3 * rtol);
  integrator.reset(0.0, stiff_oscillating_solution(0.0));
  integrator.set_stop_time(5.0);
  const double error = largest_error(
      integrator, [&] { integrator.step(); }, [&](double t, Eigen::VectorXd& y) { integrator.interpolate(t, y); });
  steps = integrator.steps();
  return error;
}

double cvode_error(double rtol, long& steps) {
  const Eigen::Matrix4d A = stiff_oscillating_matrix();
  SundialsContext context;
  CvodeOptions options;
  options.rtol = rtol;
  options.atol = 1e-3 * rtol;
  options.max_steps = 1000000;
  Cvode integrator(
      context.get(), 4, [A](double, Cvode::ConstVectorRef y, Cvode::VectorRef ydot) { ydot = A * y; }, options,
      [A](double, Cvode::ConstVectorRef, Eigen::Ref<Eigen::MatrixXd> J) { J = A; });
  integrator.reset(0.0, stiff_oscillating_solution(0.0));
  integrator.set_stop_time(5.0);
  const double error = largest_error(
      integrator, [&] { integrator.step_towards(5.0); },
      [&](double t, Eigen::VectorXd& y) { integrator.interpolate(t, 0, y); });
  steps = integrator.steps();
  return error;
}

TEST(Bdf, AStiffOscillatingLinearSystemMatchesItsClosedFormAsCloselyAsCvode) {
  for (const double rtol : {1e-6, 1e-9}) {
    long our_steps = 0, their_steps = 0;
    const double ours = bdf_error(rtol, our_steps), theirs = cvode_error(rtol, their_steps);
    RecordProperty("rtol_" + number_text(rtol), "error " + std::to_string(ours / rtol) + " rtol in " +
                                                      std::to_string(our_steps) + " steps (CVODE " +
                                                      std::to_string(theirs / rtol) + " rtol in " +
                                                      std::to_string(their_steps) + ")");
    // The 24 periods of the oscillating pair accumulate a phase error of tens of rtol in either BDF; the two differ in
    // their step sequences, not in kind: within twice CVODE's error, in at most 1.2 times its steps (measured 42
    // against 26 rtol in 1535 against 1761 steps at rtol 1e-6, 138 against 117 rtol in 4671 against 5081 at 1e-9).
    EXPECT_LT(ours, 2.0 * theirs) << "rtol " << rtol;
    EXPECT_LT(our_steps, 1.2 * their_steps) << "rtol " << rtol;
  }
}

// y'' = -y from (1, 0): g = (y0, -y0) crosses zero at pi/2 + k pi, falling first, both functions at once.
TEST(Bdf, AnOscillatorsZerosAreFoundInOrderWithTheirDirection) {
  BdfOptions options;
  options.rtol = 1e-9;
  options.atol = 1e-12;
  Eigen::Matrix2d A;
  A << 0.0, 1.0, -1.0, 0.0;
  BdfIntegrator integrator(
      2, [A](double, ConstVectorRef y, VectorRef ydot) { ydot = A * y; },
      [A](double, ConstVectorRef, Eigen::Ref<Eigen::MatrixXd> J) { J = A; }, options);
  integrator.set_roots(2, [](double, ConstVectorRef y, VectorRef g) { g << y(0), -y(0); });
  integrator.reset(0.0, Eigen::Vector2d(1.0, 0.0));
  integrator.set_stop_time(10.0);
  std::vector<double> times;
  std::vector<int> directions;
  while (integrator.time() < 10.0) {
    if (integrator.step() != BdfIntegrator::Stop::root) continue;
    times.push_back(integrator.time());
    directions.push_back(integrator.roots_found()[0]);
    EXPECT_EQ(integrator.roots_found()[1], -integrator.roots_found()[0]);
    // The state handed back is the dense output at the root: cos there is zero to the integration error.
    EXPECT_NEAR(integrator.state()(0), 0.0, 1e-8);
  }
  ASSERT_EQ(times.size(), 3u);  // pi/2, 3 pi/2, 5 pi/2 (the next, 7 pi/2 = 11.0, is past the stop)
  for (int k = 0; k < 3; ++k) {
    // The root to 100 eps (t + h) on the dense output, whose error at rtol 1e-9 over 8 s is about 1e-8.
    EXPECT_NEAR(times[k], std::numbers::pi / 2 + k * std::numbers::pi, 1e-7);
    EXPECT_EQ(directions[k], k % 2 == 0 ? -1 : 1);
  }
}

TEST(Bdf, AnInterruptEndsTheStepAtTheNextEvaluation) {
  int evaluations = 0;
  BdfOptions options;
  const Eigen::Matrix4d A = stiff_oscillating_matrix();
  BdfIntegrator integrator(
      4, [&](double, ConstVectorRef y, VectorRef ydot) { ++evaluations; ydot = A * y; },
      [A](double, ConstVectorRef, Eigen::Ref<Eigen::MatrixXd> J) { J = A; }, options);
  integrator.set_interrupt([&] { return evaluations >= 5; });
  integrator.reset(0.0, stiff_oscillating_solution(0.0));
  EXPECT_THROW(
      while (true) integrator.step(), IntegrationInterrupted);
  EXPECT_EQ(evaluations, 5);
  EXPECT_LT(integrator.time(), 1.0);
}

TEST(Bdf, ANonFiniteRightHandSideEndsInAnErrorNotAHang) {
  BdfOptions options;
  int evaluations = 0;
  BdfIntegrator integrator(
      1,
      [&](double t, ConstVectorRef y, VectorRef ydot) {
        ++evaluations;
        ydot(0) = t < 0.5 ? -y(0) : std::nan("");
      },
      [](double, ConstVectorRef, Eigen::Ref<Eigen::MatrixXd> J) { J(0, 0) = -1.0; }, options);
  integrator.reset(0.0, Eigen::VectorXd::Ones(1));
  integrator.set_stop_time(1.0);
  std::string failure;
  try {
    while (integrator.time() < 1.0) integrator.step();
  } catch (const IntegrationError& e) {
    failure = e.what();
  }
  // The step shrinks towards t = 0.5, where f stops being finite, until it falls below rounding.
  EXPECT_NE(failure.find("fell below rounding"), std::string::npos) << failure;
  EXPECT_LT(integrator.time(), 0.5 + 1e-12);
  EXPECT_LT(evaluations, 10000);
}

// The David-like arm's closed loop under Energy Pumping (candidate 2, 3 s from the generator at 2 J): this BDF and
// CVODE's at the simulation's default tolerances, both against CVODE at 1e-11 / 1e-13.
class EnergyPumpingLoop : public ::testing::Test {
 protected:
  static constexpr double kDuration_s = 3.0;
  static void SetUpTestSuite() { runs_ = new test::EnergyPumpingLoopRuns(); }
  static void TearDownTestSuite() { delete runs_; }
  static test::EnergyPumpingLoopRuns* runs_;
};
test::EnergyPumpingLoopRuns* EnergyPumpingLoop::runs_ = nullptr;

TEST_F(EnergyPumpingLoop, TheBdfIsAsAccurateAsCvodesAtTheSameTolerances) {
  const test::LoopRun reference = runs_->cvode(kDuration_s, 1e-11, 1e-13);
  const test::LoopRun ours = runs_->bdf(kDuration_s, 1e-6, 1e-7), theirs = runs_->cvode(kDuration_s, 1e-6, 1e-7);
  const double our_error = (ours.x_end - reference.x_end).lpNorm<Eigen::Infinity>();
  const double their_error = (theirs.x_end - reference.x_end).lpNorm<Eigen::Infinity>();
  RecordProperty("error_bdf", number_text(our_error));
  RecordProperty("error_cvode", number_text(their_error));
  RecordProperty("rhs_bdf_cvode", std::to_string(ours.rhs) + " " + std::to_string(theirs.rhs));
  // Two BDFs under the same local error test: the global errors are of one size, not equal (measured 6.5e-6 against
  // 1.6e-5 after 3 s); twice CVODE's leaves room for the different step sequences.
  EXPECT_LT(our_error, 2.0 * their_error);
  // And it does not buy that accuracy with more evaluations (measured 1 390 against 1 491).
  EXPECT_LT(ours.rhs, 1.1 * theirs.rhs);
  // Both are far from the reference compared with the state's size (rad, rad/s: order 1), a sanity bound.
  EXPECT_LT(our_error, 1e-3);
}

}  // namespace
}  // namespace nnm
