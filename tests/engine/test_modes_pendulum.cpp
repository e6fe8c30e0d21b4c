// Pendulums from URDF (elastic type none): the physical pendulum's period against the exact elliptic-integral formula,
// the point-mass double pendulum's linear frequencies, and every returned orbit re-integrated independently (closed-form
// equations of motion, Boost.Odeint's Runge-Kutta-Fehlberg 7(8)): a brake orbit, at constant energy.
#include <gtest/gtest.h>

#include <atomic>
#include <boost/math/special_functions/ellint_1.hpp>
#include <boost/numeric/odeint.hpp>
#include <cmath>

#include "engine/modes/modes.hpp"
#include "support/fixtures.hpp"
#include "support/test_constants.hpp"

namespace nnm {
namespace {

using test::kPi;
constexpr double kG = 9.81;

ModesRequest at_theta(const Robot& robot, double max_energy, int max_points) {
  ModesRequest request;
  request.setup.sigma_rad = robot.sigma_default_rad;
  request.setup.theta_rad = Eigen::VectorXd::Zero(robot.dof());
  request.max_energy_J = max_energy;
  request.max_points = max_points;
  return request;
}

TEST(PhysicalPendulum, PeriodMatchesTheEllipticIntegralFrom5To170Degrees) {
  const Robot robot = load_robot(test::source_dir() / "tests/fixtures/pendulum.json");
  // pendulum.urdf: m = 1.2 kg, COM d = 0.5 m below the joint, I_o = 0.02 + m d^2 = 0.32 kg m^2.
  const double m = 1.2, d = 0.5, I_o = 0.02 + m * d * d;
  const double amplitude_max = 170.0 * kPi / 180.0;
  ModesRequest request = at_theta(robot, m * kG * d * (1.0 - std::cos(amplitude_max)), 200);
  request.continuation.max_step_rad = 0.1;
  const ModesResult result = compute_modes(robot, request);
  EXPECT_NEAR(result.equilibrium.q_rad(0), 0.0, 1e-12);
  ASSERT_EQ(result.generators.size(), 1u);
  const GeneratorResult& g = result.generators[0];
  EXPECT_EQ(g.stop_reason, StopReason::energy_limit) << g.stop_detail;
  double smallest = INFINITY, largest = 0.0;
  int checked = 0;
  for (const GeneratorPoint& p : g.points) {
    const double theta0 = std::abs(p.q_plus_rad(0));
    smallest = std::min(smallest, theta0);
    largest = std::max(largest, theta0);
    EXPECT_NEAR(p.q_minus_rad(0), -p.q_plus_rad(0), 1e-8);
    if (theta0 < 5.0 * kPi / 180.0) continue;
    ++checked;
    const double T = 4.0 * std::sqrt(I_o / (m * kG * d)) * boost::math::ellint_1(std::sin(theta0 / 2.0));
    EXPECT_NEAR(p.period_s / T - 1.0, 0.0, 1e-7) << "amplitude " << theta0 * 180.0 / kPi << " deg";
    EXPECT_LT(p.residual_rad_s, 1e-9);
    EXPECT_LT(p.energy_drift, 1e-8);
    // The Fourier reference obeys the pendulum equation I_o q'' = -m g d sin q: its second derivative is analytic,
    // the fit error (~1e-11 rad) grows by harmonic^2 (< 30^2) and stays below 1e-6 of the peak acceleration.
    const double peak = m * kG * d * std::sin(theta0) / I_o;
    for (int j = 0; j < p.orbit.t_s.size(); j += 4) {
      const double t = p.orbit.t_s(j);
      const double q = p.fourier.derivative(t, 0)(0), qdd = p.fourier.derivative(t, 2)(0);
      EXPECT_NEAR((qdd + m * kG * d * std::sin(q) / I_o) / peak, 0.0, 1e-6);
    }
  }
  EXPECT_LT(smallest, 5.0 * kPi / 180.0);
  EXPECT_GT(largest, 169.0 * kPi / 180.0);  // the energy limit landed within 1e-3 of E(170 deg), i.e. 0.6 deg
  EXPECT_GT(checked, 20);
}

// Point-mass double pendulum (m = 1 kg, l = 0.5 m each) in absolute angles a1 = q1, a2 = q1 + q2.
struct DoublePendulum {
  double m = 1.0, l = 0.5;
  // x = (q1, q2, q1', q2').
  void operator()(const std::vector<double>& x, std::vector<double>& dx, double) const {
    const double a1 = x[0], a2 = x[0] + x[1], w1 = x[2], w2 = x[2] + x[3];
    const double c = std::cos(a1 - a2), s = std::sin(a1 - a2);
    // 2 l a1'' + l c a2'' = -l s w2^2 - 2 g sin a1;  l c a1'' + l a2'' = l s w1^2 - g sin a2.
    const double A11 = 2.0 * l, A12 = l * c, A21 = l * c, A22 = l;
    const double b1 = -l * s * w2 * w2 - 2.0 * kG * std::sin(a1), b2 = l * s * w1 * w1 - kG * std::sin(a2);
    const double det = A11 * A22 - A12 * A21;
    const double dd1 = (b1 * A22 - A12 * b2) / det, dd2 = (A11 * b2 - A21 * b1) / det;
    dx[0] = x[2], dx[1] = x[3], dx[2] = dd1, dx[3] = dd2 - dd1;
  }
  double energy(const std::vector<double>& x) const {
    const double a1 = x[0], a2 = x[0] + x[1], w1 = x[2], w2 = x[2] + x[3];
    const double T = 0.5 * m * l * l * (2.0 * w1 * w1 + w2 * w2 + 2.0 * w1 * w2 * std::cos(a1 - a2));
    return T - m * kG * l * (2.0 * std::cos(a1) + std::cos(a2));
  }
};

TEST(DoublePendulum, LinearFrequenciesAndReintegratedBrakeOrbits) {
  const Robot robot = load_robot(test::source_dir() / "tests/fixtures/double_pendulum.json");
  ModesRequest request = at_theta(robot, 2.0, 25);
  request.continuation.max_step_rad = 0.1;
  const ModesResult result = compute_modes(robot, request);
  // omega^2 = (g / l)(2 -+ sqrt 2); the Hessian comes from AD, M from CRBA: rounding only, 1e-12.
  ASSERT_EQ(result.linear_modes.size(), 2u);
  EXPECT_NEAR(result.linear_modes[0].omega_rad_s / std::sqrt(kG / 0.5 * (2.0 - std::sqrt(2.0))), 1.0, 1e-12);
  EXPECT_NEAR(result.linear_modes[1].omega_rad_s / std::sqrt(kG / 0.5 * (2.0 + std::sqrt(2.0))), 1.0, 1e-12);
  namespace odeint = boost::numeric::odeint;
  const DoublePendulum pendulum;
  const double E_eq = pendulum.energy({0.0, 0.0, 0.0, 0.0});
  for (const GeneratorResult& g : result.generators) {
    EXPECT_GT(g.points.size(), 5u);
    for (const GeneratorPoint& p : g.points) {
      std::vector<double> x = {p.q_plus_rad(0), p.q_plus_rad(1), 0.0, 0.0};
      const double E0 = pendulum.energy(x) - E_eq;
      EXPECT_NEAR(E0 / p.energy_J, 1.0, 1e-10);  // the closed form agrees with V_g from the URDF
      double max_drift = 0.0;
      auto observe = [&](const std::vector<double>& state, double) {
        max_drift = std::max(max_drift, std::abs(pendulum.energy(state) - E_eq - E0) / E0);
      };
      odeint::integrate_adaptive(odeint::make_controlled<odeint::runge_kutta_fehlberg78<std::vector<double>>>(1e-13, 1e-13),
                                 pendulum, x, 0.0, 0.5 * p.period_s, 1e-3, observe);
      // At T/2 the independent integration is at rest at q- within the spec's 1e-9 rad/s: Newton leaves |q'| < 5e-10
      // and CVODES (rtol 1e-12 of the amplitude) and RKF78 (1e-13) err by ~1e-10. q- agrees to 1e-10 rad (measured 2e-11).
      EXPECT_LT(std::hypot(x[2], x[3]), 1e-9) << "E = " << p.energy_J;
      EXPECT_LT(std::hypot(x[0] - p.q_minus_rad(0), x[1] - p.q_minus_rad(1)), 1e-10);
      EXPECT_LT(max_drift, 1e-8);       // independent energy conservation along the orbit (measured 3e-13)
      EXPECT_LT(p.energy_drift, 1e-8);  // the engine's own, on its samples
    }
  }
}

// An energy limit below the default seed's 1e-4 J: the seed starts at half the limit, so no point lies above it (the
// seed used to be reported at 1e-4 J with "energy limit reached"). At 1e-6 J the backbones' frequency shift is about
// E / (8 m g l) ~ 3e-8 relative, so the frequencies are the closed-form linear ones within 1e-6; the corrector moves
// the linear-mode seed within its hyperplane by a nonlinear term of the same relative order, so the seed's energy is
// half the limit within 1e-6 too.
TEST(DoublePendulum, AnEnergyLimitBelowTheSeedsKeepsEveryPointWithinIt) {
  const Robot robot = load_robot(test::source_dir() / "tests/fixtures/double_pendulum.json");
  const double max_energy_J = 1e-6;
  const ModesResult result = compute_modes(robot, at_theta(robot, max_energy_J, 8));
  const double omega_exact[2] = {std::sqrt(kG / 0.5 * (2.0 - std::sqrt(2.0))), std::sqrt(kG / 0.5 * (2.0 + std::sqrt(2.0)))};
  ASSERT_EQ(result.generators.size(), 2u);
  for (const GeneratorResult& g : result.generators) {
    SCOPED_TRACE("generator " + std::to_string(g.index) + ": " + g.stop_detail);
    EXPECT_EQ(g.stop_reason, StopReason::energy_limit);
    ASSERT_GE(g.points.size(), 2u);
    EXPECT_NEAR(g.points.front().energy_J / (0.5 * max_energy_J), 1.0, 1e-6);
    for (const GeneratorPoint& p : g.points) {
      EXPECT_LE(p.energy_J, max_energy_J);  // the landing keeps the last point at or below the limit
      EXPECT_NEAR(2.0 * kPi * p.frequency_hz / omega_exact[g.index - 1], 1.0, 1e-6);
    }
    EXPECT_GT(g.points.back().energy_J, (1.0 - 1e-3) * max_energy_J);  // and within its window below it
  }
  ModesRequest too_low = at_theta(robot, 1e-9, 8);
  try {
    compute_modes(robot, too_low);
    ADD_FAILURE() << "an energy limit of 1e-9 J was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "max_energy");
  }
}

TEST(DoublePendulum, ThreadsGiveIdenticalResultsAndCallbacksReportEveryPoint) {
  const Robot robot = load_robot(test::source_dir() / "tests/fixtures/double_pendulum.json");
  ModesRequest request = at_theta(robot, 1.0, 8);
  request.threads = 1;
  const ModesResult one = compute_modes(robot, request);
  request.threads = 2;
  int progress_calls = 0, last_done = 0, point_calls = 0;
  ModesCallbacks callbacks;
  callbacks.on_progress = [&](const ModesProgress& p) {
    ++progress_calls;
    EXPECT_EQ(p.points_done, last_done + 1);
    EXPECT_EQ(p.points_budget, 16);
    last_done = p.points_done;
  };
  callbacks.on_point = [&](int generator, const GeneratorPoint&) {
    ++point_calls;
    EXPECT_TRUE(generator == 1 || generator == 2);
  };
  const ModesResult two = compute_modes(robot, request, callbacks);
  EXPECT_EQ(progress_calls, two.points);
  EXPECT_EQ(point_calls, two.points);
  ASSERT_EQ(one.generators.size(), two.generators.size());
  for (std::size_t k = 0; k < one.generators.size(); ++k) {
    ASSERT_EQ(one.generators[k].points.size(), two.generators[k].points.size());
    for (std::size_t i = 0; i < one.generators[k].points.size(); ++i)
      EXPECT_EQ(one.generators[k].points[i].q_plus_rad, two.generators[k].points[i].q_plus_rad);
  }
  // Cancelling from a callback stops both workers; the result keeps what was found and says so.
  std::atomic<bool> cancel{false};
  callbacks = {};
  callbacks.cancel = &cancel;
  callbacks.on_point = [&](int, const GeneratorPoint&) { cancel = true; };
  request.max_points = 50;
  const ModesResult cancelled = compute_modes(robot, request, callbacks);
  EXPECT_TRUE(cancelled.cancelled);
  EXPECT_LE(cancelled.points, 4);
}

}  // namespace
}  // namespace nnm
