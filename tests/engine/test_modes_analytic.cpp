// Generators of systems with known answers: Duffing (exact cn/K period), the Kerschen et al. 2009 2-DOF system (linear
// frequencies, hardening backbones, published brake-orbit points), a linear system (straight generators, constant
// period, exact Floquet multipliers).
#include <gtest/gtest.h>

#include <boost/math/special_functions/ellint_1.hpp>
#include <cmath>

#include "engine/modes/analytic_systems.hpp"
#include "engine/modes/generator.hpp"
#include "engine/modes/linear_modes.hpp"
#include "support/test_constants.hpp"

namespace nnm {
namespace {

using test::kPi;

GeneratorSetup setup_for(ConservativeSystem& system, int mode, double max_energy, int max_points) {
  const Eigen::VectorXd q_eq = Eigen::VectorXd::Zero(system.dof());
  GeneratorSetup setup;
  setup.q_eq_rad = q_eq;
  setup.potential_eq_J = system.potential(q_eq);
  setup.mode = linear_modes(system, q_eq)[mode - 1];
  setup.max_energy_J = max_energy;
  setup.max_points = max_points;
  return setup;
}

// The spec's tolerances hold at every point (physics.md 2): residual and energy drift.
void expect_spec_tolerances(const GeneratorResult& g) {
  for (const GeneratorPoint& p : g.points) {
    EXPECT_LT(p.residual_rad_s, 1e-9);
    EXPECT_LT(p.energy_drift, 1e-8);
  }
}

TEST(DuffingGenerator, PeriodMatchesTheExactCnSolution) {
  // m x'' + k x + k3 x^3 = 0 from rest at A: x = A cn(W t, kappa), W^2 = (k + k3 A^2) / m, kappa^2 = k3 A^2 / (2 m W^2),
  // T = 4 K(kappa) / W.
  const double m = 2.0, k = 3.0, k3 = 1.5;
  ConstantMassSystem duffing = duffing_oscillator(m, k, k3);
  GeneratorSetup setup = setup_for(duffing, 1, 20.0, 60);
  setup.options.max_step_rad = 0.2;
  const GeneratorResult g = trace_generator(duffing, setup);
  EXPECT_EQ(g.stop_reason, StopReason::energy_limit) << g.stop_detail;
  ASSERT_GT(g.points.size(), 10u);
  EXPECT_NEAR(g.points.back().energy_J, 20.0, 20.0 * 1e-3);  // landed on the limit within its 1e-3 tolerance
  expect_spec_tolerances(g);
  for (const GeneratorPoint& p : g.points) {
    const double A = p.q_plus_rad(0);
    const double W = std::sqrt((k + k3 * A * A) / m), kappa = std::sqrt(k3 * A * A / (2.0 * m * W * W));
    const double T = 4.0 * boost::math::ellint_1(kappa) / W;
    // Newton leaves |q'(T/2)| < 5e-10 and CVODES (rtol 1e-12) errs ~1e-11 relative: 1e-8 keeps two digits of margin.
    EXPECT_NEAR(p.period_s / T - 1.0, 0.0, 1e-8) << "A = " << A;
    EXPECT_NEAR(p.q_minus_rad(0), -A, 1e-8 * A);  // symmetric potential
    EXPECT_NEAR(p.energy_J, 0.5 * k * A * A + 0.25 * k3 * std::pow(A, 4), 1e-12 * p.energy_J);
    // A 1-DOF monodromy is a Jordan block at +1: det = 1 (Liouville) and trace = 2, to the sensitivities' accuracy.
    ASSERT_EQ(p.floquet.size(), 2u);
    EXPECT_NEAR(std::abs(p.floquet[0] * p.floquet[1] - 1.0), 0.0, 1e-7);
    EXPECT_NEAR(std::abs(p.floquet[0] + p.floquet[1] - 2.0), 0.0, 1e-7);
    EXPECT_TRUE(p.stable);
  }
  for (std::size_t i = 1; i < g.points.size(); ++i) EXPECT_GT(g.points[i].energy_J, g.points[i - 1].energy_J);
}

// Distance from the point x to the generator's q+ curve, locally x2(x1) by cubic interpolation through the four points
// around x(0): |x2(x1) - x(1)| / sqrt(1 + x2'(x1)^2).
double distance_to_generator(const GeneratorResult& g, const Eigen::Vector2d& x) {
  const auto& p = g.points;
  for (std::size_t i = 1; i + 2 < p.size(); ++i) {
    if (!((p[i].q_plus_rad(0) - x(0)) * (p[i + 1].q_plus_rad(0) - x(0)) <= 0.0)) continue;
    auto x2 = [&](double x1) {
      double sum = 0.0;
      for (std::size_t a = i - 1; a <= i + 2; ++a) {
        double w = 1.0;
        for (std::size_t b = i - 1; b <= i + 2; ++b)
          if (b != a) w *= (x1 - p[b].q_plus_rad(0)) / (p[a].q_plus_rad(0) - p[b].q_plus_rad(0));
        sum += w * p[a].q_plus_rad(1);
      }
      return sum;
    };
    const double slope = (x2(x(0) + 1e-4) - x2(x(0) - 1e-4)) / 2e-4;  // of the interpolating cubic
    return std::abs(x2(x(0)) - x(1)) / std::sqrt(1.0 + slope * slope);
  }
  ADD_FAILURE() << "x1 = " << x(0) << " is not on the generator";
  return NAN;
}

TEST(KerschenTwoDof, BackbonesHardenAndPassThroughThePublishedPoints) {
  ConstantMassSystem system = kerschen_two_dof();
  const std::vector<LinearMode> modes = linear_modes(system, Eigen::Vector2d::Zero());
  // omega^2 = 1 and 3 (M = I, K = [[2, -1], [-1, 2]]): eigenvalues to rounding.
  EXPECT_NEAR(modes[0].frequency_hz, 1.0 / (2.0 * kPi), 1e-14);
  EXPECT_NEAR(modes[1].frequency_hz, std::sqrt(3.0) / (2.0 * kPi), 1e-14);
  // Kerschen et al., MSSP 23 (2009), the high-energy NNM motions: in-phase from (3.319, 11.134), out-of-phase from
  // (10.188, -0.262), at rest. Branch points (tongues) are flagged but continued through to reach them.
  const double published[2][2] = {{3.319, 11.134}, {10.188, -0.262}};
  for (int mode = 1; mode <= 2; ++mode) {
    GeneratorSetup setup = setup_for(system, mode, mode == 1 ? 200.0 : 2000.0, 200);
    setup.options.max_step_rad = 0.25;
    const GeneratorResult g = trace_generator(system, setup);
    EXPECT_EQ(g.stop_reason, StopReason::energy_limit) << g.stop_detail;
    expect_spec_tolerances(g);
    for (std::size_t i = 1; i < g.points.size(); ++i) {
      EXPECT_GT(g.points[i].frequency_hz, g.points[i - 1].frequency_hz) << "mode " << mode << " point " << i;
      const Eigen::VectorXd& q = g.points[i].q_plus_rad;
      EXPECT_EQ(q(0) * q(1) > 0.0, mode == 1);  // in-phase: same signs; out-of-phase: opposite
    }
    EXPECT_NEAR(g.points.front().frequency_hz, modes[mode - 1].frequency_hz, 1e-4 * modes[mode - 1].frequency_hz);
    // The in-phase backbone loses stability once, where its non-trivial multiplier pair passes through +1 onto the
    // real axis (a branch point near 40 J); the out-of-phase one has none up to 2000 J.
    int branch_points = 0;
    for (std::size_t i = 1; i < g.points.size(); ++i) {
      if (!g.points[i].branch_point) continue;
      ++branch_points;
      EXPECT_TRUE(g.points[i - 1].stable);
      EXPECT_FALSE(g.points[i].stable);
    }
    EXPECT_EQ(branch_points, mode == 1 ? 1 : 0);
    // Published to 3 decimals: rounding moves the point up to 7.1e-4 off the curve; 1e-3.
    EXPECT_LT(distance_to_generator(g, Eigen::Vector2d(published[mode - 1][0], published[mode - 1][1])), 1e-3)
        << "mode " << mode;
  }
}

TEST(KerschenTwoDof, InPhaseGeneratorStopsAtItsBranchPoint) {
  ConstantMassSystem system = kerschen_two_dof();
  GeneratorSetup setup = setup_for(system, 1, 200.0, 200);
  setup.options.max_step_rad = 0.25;
  setup.options.at_branch_point = BranchPointAction::stop;
  const GeneratorResult g = trace_generator(system, setup);
  EXPECT_EQ(g.stop_reason, StopReason::branch_point) << g.stop_detail;
  ASSERT_GE(g.points.size(), 2u);
  EXPECT_TRUE(g.points.back().branch_point);
  // Between the last stable orbit and the first unstable one the non-trivial pair passes through +1.
  const GeneratorPoint& before = g.points[g.points.size() - 2];
  EXPECT_TRUE(before.stable);
  EXPECT_GT(before.energy_J, 20.0);
  EXPECT_LT(g.points.back().energy_J, 60.0);
}

TEST(LinearSystem, GeneratorsAreStraightWithConstantPeriodAndExactMultipliers) {
  Eigen::Matrix2d M, K;
  M << 2.0, 0.3, 0.3, 1.0;
  K << 5.0, -1.0, -1.0, 3.0;
  ConstantMassSystem system = linear_system(M, K);
  const std::vector<LinearMode> modes = linear_modes(system, Eigen::Vector2d::Zero());
  for (int mode = 1; mode <= 2; ++mode) {
    GeneratorSetup setup = setup_for(system, mode, 5.0, 40);
    setup.options.max_step_rad = 0.2;
    const GeneratorResult g = trace_generator(system, setup);
    EXPECT_EQ(g.stop_reason, StopReason::energy_limit) << g.stop_detail;
    expect_spec_tolerances(g);
    const LinearMode& lm = modes[mode - 1];
    const LinearMode& other = modes[2 - mode];
    const Eigen::Vector2d v = lm.shape.normalized();
    for (const GeneratorPoint& p : g.points) {
      const Eigen::Vector2d q = p.q_plus_rad;
      // Straight along v_k, q- = -q+, T = 2 pi / omega_k: to the Newton residual over omega (1e-9 / 1.3), 1e-9.
      EXPECT_NEAR((q - q.dot(v) * v).norm() / q.norm(), 0.0, 1e-9);
      EXPECT_NEAR((p.q_minus_rad + q).norm() / q.norm(), 0.0, 1e-9);
      EXPECT_NEAR(p.period_s * lm.omega_rad_s / (2.0 * kPi) - 1.0, 0.0, 1e-9);
      // Multipliers: the trivial pair at +1 and exp(+-i omega_j T) of the other mode, all on the unit circle.
      ASSERT_EQ(p.floquet.size(), 4u);
      const double angle = std::remainder(other.omega_rad_s * p.period_s, 2.0 * kPi);
      int matched = 0;
      for (const std::complex<double>& mu : p.floquet) {
        EXPECT_NEAR(std::abs(mu), 1.0, 1e-7);
        if (std::abs(mu - std::polar(1.0, angle)) < 1e-7 || std::abs(mu - std::polar(1.0, -angle)) < 1e-7) ++matched;
      }
      EXPECT_EQ(matched, 2);
      EXPECT_TRUE(p.stable);
      EXPECT_FALSE(p.branch_point);
    }
  }
}

TEST(Generator, StopsWhenCancelledAndAtItsPointBudget) {
  ConstantMassSystem system = kerschen_two_dof();
  GeneratorSetup setup = setup_for(system, 1, 100.0, 7);
  EXPECT_EQ(trace_generator(system, setup).points.size(), 7u);
  EXPECT_EQ(trace_generator(system, setup).stop_reason, StopReason::point_budget);
  std::atomic<bool> cancel{false};
  setup.max_points = 100;
  int seen = 0;
  const GeneratorResult g = trace_generator(system, setup, [&](const GeneratorPoint&) {
    if (++seen == 3) cancel = true;
  }, &cancel);
  EXPECT_EQ(g.stop_reason, StopReason::cancelled);
  EXPECT_EQ(g.points.size(), 3u);
}

}  // namespace
}  // namespace nnm
