// Branch switching (issue 10): at a branch point of brake orbits the generator can follow the bifurcating branch. Two
// identical hardening Duffing oscillators with a weak spring between them lose the stability of their anti-phase mode
// where a symmetric perturbation becomes a brake orbit of its own (a Hill equation, solved here independently), and
// the branch born there is the localized mode (Vakakis 1992). On the David-like arm the switch leaves generator 2 at
// its branch point for the other branch through it.
#include <gtest/gtest.h>

#include <boost/math/special_functions/ellint_1.hpp>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "engine/modes/analytic_systems.hpp"
#include "engine/modes/branch_switch.hpp"
#include "engine/modes/generator.hpp"
#include "engine/modes/linear_modes.hpp"
#include "support/david_arm.hpp"

namespace nnm {
namespace {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;

constexpr double kCoupling = 0.1;  // k: x'' + x + x^3 + k (x - y) = 0, y'' + y + y^3 + k (y - x) = 0

double potential(double x, double y) {
  return 0.5 * (x * x + y * y) + 0.25 * (x * x * x * x + y * y * y * y) + 0.5 * kCoupling * (x - y) * (x - y);
}

ConstantMassSystem coupled_duffings() {
  ConstantMassSystem::Potential v;
  v.value = [](const Eigen::VectorXd& q) { return potential(q(0), q(1)); };
  v.gradient = [](const Eigen::VectorXd& q) {
    return Eigen::Vector2d(q(0) + q(0) * q(0) * q(0) + kCoupling * (q(0) - q(1)),
                           q(1) + q(1) * q(1) * q(1) + kCoupling * (q(1) - q(0)))
        .eval();
  };
  v.hessian = [](const Eigen::VectorXd& q) {
    Eigen::Matrix2d h;
    h << 1.0 + 3.0 * q(0) * q(0) + kCoupling, -kCoupling, -kCoupling, 1.0 + 3.0 * q(1) * q(1) + kCoupling;
    return Eigen::MatrixXd(h);
  };
  return ConstantMassSystem(Eigen::Matrix2d::Identity(), v);
}

// The anti-phase orbit (x, y) = (X, -X), X'' + (1 + 2k) X + X^3 = 0 from rest at A, with a symmetric perturbation
// u = dx + dy: u'' + (1 + 3 X^2) u = 0 from (1, 0). Its half period is 2 K(kappa) / W (W^2 = 1 + 2k + A^2, kappa^2 =
// A^2 / (2 W^2)), and where u'(T/2) = 0 a symmetric brake orbit branches off. Returns u'(T/2), by RKF78 at 1e-13.
double symmetric_perturbation_rate_at_half_period(double A) {
  const double w2 = 1.0 + 2.0 * kCoupling, W = std::sqrt(w2 + A * A), kappa = A / (std::sqrt(2.0) * W);
  const double half_period = 2.0 * boost::math::ellint_1(kappa) / W;
  State s = {A, 0.0, 1.0, 0.0};
  const auto rhs = [w2](const State& z, State& dz, double) {
    dz = {z[1], -w2 * z[0] - z[0] * z[0] * z[0], z[3], -(1.0 + 3.0 * z[0] * z[0]) * z[2]};
  };
  odeint::integrate_adaptive(odeint::make_controlled<odeint::runge_kutta_fehlberg78<State>>(1e-13, 1e-13), rhs, s, 0.0,
                             half_period, 1e-3);
  return s[3];
}

// The energy of the branch point on the anti-phase mode by bisection of u'(T/2) in A (to 1e-12 in A).
double anti_phase_branch_point_energy(double A_low, double A_high) {
  double f_low = symmetric_perturbation_rate_at_half_period(A_low);
  EXPECT_LT(f_low * symmetric_perturbation_rate_at_half_period(A_high), 0.0) << "the bracket must hold a sign change";
  while (A_high - A_low > 1e-12) {
    const double A = 0.5 * (A_low + A_high), f = symmetric_perturbation_rate_at_half_period(A);
    if (f * f_low > 0.0) {
      A_low = A, f_low = f;
    } else {
      A_high = A;
    }
  }
  const double A = 0.5 * (A_low + A_high);
  return potential(A, -A);
}

GeneratorResult anti_phase_generator(BranchPointAction action) {
  ConstantMassSystem system = coupled_duffings();
  GeneratorSetup setup;
  setup.q_eq_rad = Eigen::Vector2d::Zero();
  setup.potential_eq_J = 0.0;
  setup.mode = linear_modes(system, setup.q_eq_rad)[1];  // omega^2 = 1 + 2k
  setup.max_energy_J = 2.0;
  setup.max_points = 200;
  // Short steps put the first points of the new branch near the branch point, where its expansion below holds.
  setup.options.max_step_rad = 0.02;
  setup.options.at_branch_point = action;
  return trace_generator(system, setup);
}

TEST(BifurcatingDirection, IsTheNullVectorOrthogonalToTheTangent) {
  Eigen::MatrixXd J(2, 3);
  J << 2.0, 0.0, 0.0, -1.0, 0.0, 0.0;  // null space: e2, e3
  const Eigen::VectorXd d = bifurcating_direction(J, Eigen::Vector3d(0.0, 0.6, 0.8));
  // Exactly null and unit, orthogonal to t, to rounding: 1e-14.
  EXPECT_LT((J * d).norm(), 1e-14);
  EXPECT_NEAR(d.norm(), 1.0, 1e-14);
  EXPECT_NEAR(d.dot(Eigen::Vector3d(0.0, 0.6, 0.8)), 0.0, 1e-14);
  EXPECT_THROW(bifurcating_direction(J, Eigen::Vector2d(1.0, 0.0)), std::invalid_argument);
  EXPECT_THROW(bifurcating_direction(Eigen::MatrixXd(2, 2), Eigen::Vector3d(1.0, 0.0, 0.0)), std::invalid_argument);
}

TEST(CoupledDuffings, TheSwitchFollowsTheLocalizedModeFromTheAntiPhaseBranchPoint) {
  const GeneratorResult through = anti_phase_generator(BranchPointAction::continue_through);
  const GeneratorResult switched = anti_phase_generator(BranchPointAction::switch_branch);
  ASSERT_EQ(through.stop_reason, StopReason::energy_limit) << through.stop_detail;
  ASSERT_EQ(switched.stop_reason, StopReason::energy_limit) << switched.stop_detail;
  std::size_t flagged = 0;
  for (std::size_t i = 1; i < through.points.size() && flagged == 0; ++i)
    if (through.points[i].branch_point) flagged = i;
  ASSERT_GT(flagged, 0u) << "the anti-phase mode has a branch point below 2 J";
  // The independent branch point lies between the two points the test brackets it with.
  const double A_before = through.points[flagged - 1].q_plus_rad(0), A_after = through.points[flagged].q_plus_rad(0);
  const double E_bp = anti_phase_branch_point_energy(A_before, A_after);
  EXPECT_GT(E_bp, through.points[flagged - 1].energy_J);
  EXPECT_LT(E_bp, through.points[flagged].energy_J);

  // The new branch meets the anti-phase one there: near a pitchfork E = E_bp + c1 a^2 + c2 a^4 + .. in the asymmetry
  // a = (x0 + y0) / (x0 - y0). The quadratic in a^2 through its first three points (a^2 = 0.0015 .. 0.013), at a = 0,
  // leaves out the a^6 term, about a0^2 a1^2 a2^2 = 1.2e-7 times a coefficient of order one; 1e-5 (measured 4e-7).
  ASSERT_GT(switched.points.size(), flagged + 3);
  double a2[3], E[3];
  for (int j = 0; j < 3; ++j) {
    const Eigen::VectorXd& q = switched.points[flagged + 1 + j].q_plus_rad;
    a2[j] = std::pow((q(0) + q(1)) / (q(0) - q(1)), 2);
    E[j] = switched.points[flagged + 1 + j].energy_J;
  }
  const double d01 = (E[1] - E[0]) / (a2[1] - a2[0]), d12 = (E[2] - E[1]) / (a2[2] - a2[1]);
  const double d012 = (d12 - d01) / (a2[2] - a2[0]);
  const double E_meet = E[0] - d01 * a2[0] + d012 * a2[0] * a2[1];
  EXPECT_NEAR(E_meet / E_bp, 1.0, 1e-5) << "E_bp " << E_bp << " J";

  // Up to the branch point both runs trace the same orbits; from the next point on, the bifurcating branch.
  ASSERT_GT(switched.points.size(), flagged + 5);
  for (std::size_t i = 0; i <= flagged; ++i) {
    EXPECT_EQ(switched.points[i].energy_J, through.points[i].energy_J) << "point " << i;
    EXPECT_FALSE(switched.points[i].switched_branch);
  }
  double previous_asymmetry = 0.0;
  for (std::size_t i = flagged + 1; i < switched.points.size(); ++i) {
    const GeneratorPoint& p = switched.points[i];
    SCOPED_TRACE("point " + std::to_string(i) + " at E = " + std::to_string(p.energy_J));
    EXPECT_TRUE(p.switched_branch);
    // Off the anti-phase line x = -y, ever more so (the motion localizes in one oscillator).
    const double asymmetry = std::abs(p.q_plus_rad(0) + p.q_plus_rad(1)) / std::abs(p.q_plus_rad(0) - p.q_plus_rad(1));
    EXPECT_GT(asymmetry, previous_asymmetry);
    previous_asymmetry = asymmetry;
    // A brake orbit by an independent integration (RKF78 at 1e-13 on the closed form): at rest at q- at T/2, within
    // the spec's 1e-9 rad/s (Newton leaves 5e-10, CVODES and RKF78 err by about 1e-11 here).
    State s = {p.q_plus_rad(0), p.q_plus_rad(1), 0.0, 0.0};
    const auto rhs = [](const State& z, State& dz, double) {
      dz = {z[2], z[3], -(z[0] + z[0] * z[0] * z[0] + kCoupling * (z[0] - z[1])),
            -(z[1] + z[1] * z[1] * z[1] + kCoupling * (z[1] - z[0]))};
    };
    odeint::integrate_adaptive(odeint::make_controlled<odeint::runge_kutta_fehlberg78<State>>(1e-13, 1e-13), rhs, s,
                               0.0, 0.5 * p.period_s, 1e-3);
    EXPECT_LT(std::hypot(s[2], s[3]), 1e-9);
    EXPECT_LT(std::hypot(s[0] - p.q_minus_rad(0), s[1] - p.q_minus_rad(1)), 1e-9);
    EXPECT_NEAR(potential(p.q_plus_rad(0), p.q_plus_rad(1)), p.energy_J, 1e-12);
  }
  // At 2 J one oscillator carries the motion: its amplitude is more than 5 times the other's (measured 14).
  const Eigen::VectorXd& q_end = switched.points.back().q_plus_rad;
  EXPECT_GT(std::max(std::abs(q_end(0)), std::abs(q_end(1))), 5.0 * std::min(std::abs(q_end(0)), std::abs(q_end(1))));
}

// Kerschen et al.'s in-phase mode loses stability near 40 J by a multiplier pair alone (det [J; t^T] keeps its sign):
// no other branch of brake orbits passes there, so the switch leaves the generator as it was.
TEST(KerschenTwoDof, AMultiplierPairAloneHasNoBranchToSwitchTo) {
  ConstantMassSystem system = kerschen_two_dof();
  GeneratorSetup setup;
  setup.q_eq_rad = Eigen::Vector2d::Zero();
  setup.mode = linear_modes(system, setup.q_eq_rad)[0];
  setup.max_energy_J = 200.0;
  setup.max_points = 200;
  setup.options.max_step_rad = 0.25;
  const GeneratorResult through = trace_generator(system, setup);
  setup.options.at_branch_point = BranchPointAction::switch_branch;
  const GeneratorResult switched = trace_generator(system, setup);
  ASSERT_EQ(switched.points.size(), through.points.size());
  int flagged = 0;
  for (std::size_t i = 0; i < switched.points.size(); ++i) {
    EXPECT_EQ(switched.points[i].energy_J, through.points[i].energy_J);
    EXPECT_FALSE(switched.points[i].switched_branch);
    flagged += switched.points[i].branch_point;
  }
  EXPECT_EQ(flagged, 1);
}

// Generator 2 of the soft setup (sigma 0, q_eq (-26, 9, 7.5, 60) deg) meets a branch point between 7 and 12 mJ, after
// a fold at 12 mJ: through it the generator goes on to lower frequencies, the switch takes the other branch, whose
// frequency rises. Both are brake orbits within the spec's tolerances.
TEST(DavidBranchSwitch, Generator2TakesTheOtherBranchThroughItsBranchPoint) {
  ModesRequest request;
  request.setup.sigma_rad = Eigen::VectorXd::Zero(4);
  request.setup.q_eq_rad = Eigen::Vector4d(-26.0, 9.0, 7.5, 60.0) * (std::numbers::pi / 180.0);
  request.generators = {2};
  request.max_points = 24;
  const GeneratorResult through = compute_modes(test::david_arm(), request).generators.at(0);
  request.continuation.at_branch_point = BranchPointAction::switch_branch;
  const GeneratorResult switched = compute_modes(test::david_arm(), request).generators.at(0);
  std::size_t first = 0;
  while (first < switched.points.size() && !switched.points[first].switched_branch) ++first;
  ASSERT_GT(first, 0u) << "the seed is on the generator's own branch";
  ASSERT_LT(first + 3, switched.points.size()) << "a switch, and points on the new branch";
  ASSERT_TRUE(switched.points[first - 1].branch_point);
  for (std::size_t i = 0; i < first; ++i) EXPECT_EQ(switched.points[i].energy_J, through.points[i].energy_J);
  for (std::size_t i = first; i < switched.points.size(); ++i) {
    const GeneratorPoint& p = switched.points[i];
    EXPECT_TRUE(p.switched_branch);
    EXPECT_LT(p.residual_rad_s, 1e-9);
    EXPECT_LT(p.energy_drift, 1e-8);
  }
  // Beyond the branch point the frequency of the other branch rises, that of the one continued through falls
  // (measured two points on: 1.797 Hz at 0.072 J and 1.738 Hz at 0.149 J, against 1.770 Hz at the branch point).
  const double f_bp_hz = switched.points[first - 1].frequency_hz;
  EXPECT_GT(switched.points[first + 2].frequency_hz, f_bp_hz);
  EXPECT_LT(through.points[first + 2].frequency_hz, f_bp_hz);
}

}  // namespace
}  // namespace nnm
