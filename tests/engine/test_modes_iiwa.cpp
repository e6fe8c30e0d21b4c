// The 7-DOF fixture (tests/fixtures/iiwa14_elastic.json: Drake's iiwa 14 with series-elastic linear springs): all seven
// generators to 2 J within 40 points each, to the spec's tolerances. Prints per generator its points, stop reason and
// the time per point (not asserted: the machine is shared).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <numbers>

#include "engine/modes/brake_orbit_shooter.hpp"
#include "engine/modes/equilibrium.hpp"
#include "engine/modes/linear_modes.hpp"
#include "engine/modes/locked_motor_arm.hpp"
#include "engine/modes/modes.hpp"
#include "support/fixtures.hpp"
#include "support/reference_monodromy.hpp"

namespace nnm {
namespace {

TEST(IiwaModes, SevenGeneratorsComputeToTheSpecsTolerances) {
  const Robot robot = load_robot(test::source_dir() / "tests" / "fixtures" / "iiwa14_elastic.json");
  ASSERT_EQ(robot.dof(), 7);
  const Preset& preset = robot.preset("bent");
  ModesRequest request;
  request.setup.sigma_rad = preset.sigma_rad;
  request.setup.q_eq_rad = preset.q_eq_rad;
  request.max_energy_J = 2.0;
  request.max_points = 40;
  request.threads = 1;  // the time per point of one core
  std::vector<double> seconds_per_generator;
  auto last = std::chrono::steady_clock::now();
  ModesCallbacks callbacks;
  callbacks.on_point = [&](int generator, const GeneratorPoint&) {
    seconds_per_generator.resize(std::max<std::size_t>(seconds_per_generator.size(), generator));
    const auto now = std::chrono::steady_clock::now();
    seconds_per_generator[generator - 1] += std::chrono::duration<double>(now - last).count();
    last = now;
  };
  const ModesResult result = compute_modes(robot, request, callbacks);
  ASSERT_EQ(result.generators.size(), 7u);
  ASSERT_EQ(result.linear_modes.size(), 7u);
  for (const GeneratorResult& g : result.generators) {
    SCOPED_TRACE("generator " + std::to_string(g.index) + ": " + g.stop_detail);
    ASSERT_GE(g.points.size(), 2u);
    EXPECT_NE(g.stop_reason, StopReason::min_step);
    EXPECT_LE(g.points.back().energy_J, 2.0 * (1.0 + 1e-3));
    const LinearMode& mode = result.linear_modes[g.index - 1];
    EXPECT_NEAR(g.points.front().frequency_hz / mode.frequency_hz, 1.0, 1e-4);  // the seed is the linear mode
    for (const GeneratorPoint& p : g.points) {
      EXPECT_LT(p.residual_rad_s, 1e-9);
      EXPECT_LT(p.energy_drift, 1e-8);
      EXPECT_LT(p.fourier_fit_error_rad, 1e-9);
    }
    std::printf("[ iiwa ] generator %d (%.3f Hz): %zu points, %s at E = %.4g J, %.1f ms per point\n", g.index,
                mode.frequency_hz, g.points.size(), stop_reason_name(g.stop_reason), g.points.back().energy_J,
                1e3 * seconds_per_generator[g.index - 1] / static_cast<double>(g.points.size()));
  }
  std::printf("[ iiwa ] %d points in %.2f s\n", result.points, result.seconds);
}

// The fixture's "bent" set-up with its motors locked at the equilibrium, and its linear modes.
struct LockedIiwa {
  Robot robot = load_robot(test::source_dir() / "tests" / "fixtures" / "iiwa14_elastic.json");
  std::shared_ptr<const ElasticArm> arm =
      std::make_shared<const ElasticArm>(make_elastic_arm(robot, robot.preset("bent").sigma_rad));
  Equilibrium eq = equilibrium_from_link(*arm, robot.preset("bent").q_eq_rad);
  LockedMotorArm system{arm, eq.theta_rad};
  std::vector<LinearMode> modes = linear_modes(system, eq.q_rad);
};

// Issue 10's stiff, light wrist: along the slowest mode's orbit (2.4 Hz) the sensitivities from the identity excite the
// wrist (51 Hz). Newton's position sensitivities stay outside the error test, so they cost no steps beyond a plain shot
// and still give dr/dq0 to the integration's accuracy; the full shot (the monodromy) takes the plain shot's orbit and
// a Magnus integrator's steps on it (printed; test_modes_magnus checks it against DOP853's columns).
TEST(IiwaModes, NewtonSensitivitiesDoNotMakeTheSlowOrbitResolveTheWrist) {
  LockedIiwa iiwa;
  const Equilibrium& eq = iiwa.eq;
  const std::vector<LinearMode>& modes = iiwa.modes;
  ASSERT_GT(modes.back().omega_rad_s, 20.0 * modes.front().omega_rad_s);
  const LinearMode& slow = modes.front();
  const Eigen::VectorXd q0 = eq.q_rad + 0.05 * slow.shape / slow.shape.norm();
  const double tau_s = std::numbers::pi / slow.omega_rad_s;
  BrakeOrbitShooter shooter(iiwa.system, eq.q_rad, 1e-12);
  const long plain_steps = shooter.shoot(q0, tau_s, 64, ShotSensitivities::none).steps;
  const BrakeOrbitShot position = shooter.shoot(q0, tau_s, 64, ShotSensitivities::position);
  const BrakeOrbitShot full = shooter.shoot(q0, tau_s, 64, ShotSensitivities::full);
  ASSERT_EQ(position.flow_jacobian.cols(), 7);
  ASSERT_EQ(full.flow_jacobian.cols(), 14);
  std::printf("[ iiwa ] steps along mode 1's half period: plain %ld, position sensitivities %ld, full %ld + %ld Magnus\n",
              plain_steps, position.steps, full.steps, full.monodromy_steps);
  EXPECT_EQ(full.steps, plain_steps);  // the full shot's orbit is the plain one
  EXPECT_LE(position.steps, plain_steps + plain_steps / 10);
  // Newton's block dv(tau)/dq0 against the monodromy's, entries O(omega) = O(10) 1/s; 1e-5 relative is far below what
  // slows Newton down.
  const Eigen::MatrixXd newton_block = position.flow_jacobian.bottomRows(7);
  const Eigen::MatrixXd full_block = full.flow_jacobian.bottomLeftCorner(7, 7);
  EXPECT_LT((newton_block - full_block).cwiseAbs().maxCoeff(), 1e-5 * full_block.cwiseAbs().maxCoeff());
}

// Newton's coarse shots (rtol 1e3 times the fine one's): the corrector uses them only while the residual should be above
// 1e3 times its 5e-10 rad/s tolerance, so their end velocity (the residual) must be within a fifth of that, 1e-7 rad/s,
// of the fine shot's (an inexact Newton step then still gains a factor of about five), at fewer steps (order 8:
// (1e3)^(1/8) = 2.4 times fewer on a smooth orbit; at least 1.5 asked). The monodromy is never coarse.
TEST(IiwaModes, CoarseShotsAreCloseEnoughForNewtonAndCheaper) {
  LockedIiwa iiwa;
  const Equilibrium& eq = iiwa.eq;
  const LinearMode& mode = iiwa.modes[3];
  const Eigen::VectorXd q0 = eq.q_rad + 0.1 * mode.shape / mode.shape.norm();
  const double tau_s = std::numbers::pi / mode.omega_rad_s;
  BrakeOrbitShooter shooter(iiwa.system, eq.q_rad, 1e-12);
  const BrakeOrbitShot fine = shooter.shoot(q0, tau_s, 1, ShotSensitivities::none);
  const BrakeOrbitShot coarse = shooter.shoot(q0, tau_s, 1, ShotSensitivities::none, ShotAccuracy::coarse);
  std::printf("[ iiwa ] mode 4's half period: fine %ld steps, coarse %ld, end velocities %.1e rad/s apart\n", fine.steps,
              coarse.steps, (coarse.v_end_rad_s - fine.v_end_rad_s).lpNorm<Eigen::Infinity>());
  EXPECT_LT((coarse.v_end_rad_s - fine.v_end_rad_s).lpNorm<Eigen::Infinity>(), 1e-7);
  EXPECT_GT((coarse.v_end_rad_s - fine.v_end_rad_s).lpNorm<Eigen::Infinity>(), 0.0);  // it did integrate differently
  EXPECT_LT(1.5 * static_cast<double>(coarse.steps), static_cast<double>(fine.steps));
  EXPECT_THROW(shooter.shoot(q0, tau_s, 1, ShotSensitivities::full, ShotAccuracy::coarse), std::invalid_argument);
}

// Issue 10's stiff, light wrist along the slowest mode's half period (2.4 Hz; the wrist at 51 Hz): the Magnus
// monodromy on the plain shot's orbit against DOP853's columns at 1e-12 (1e3 times tighter than the shooter's were).
TEST(IiwaModes, TheSlowMonodromyByMagnusAgreesWithDop853sColumns) {
  LockedIiwa iiwa;
  const LinearMode& slow = iiwa.modes.front();
  ASSERT_GT(iiwa.modes.back().omega_rad_s, 20.0 * slow.omega_rad_s);
  const double tau_s = std::numbers::pi / slow.omega_rad_s;
  BrakeOrbitShooter shooter(iiwa.system, iiwa.eq.q_rad, 1e-12);
  for (const double amplitude_rad : {0.01, 0.2}) {
    const Eigen::VectorXd q0 = iiwa.eq.q_rad + amplitude_rad * slow.shape / slow.shape.lpNorm<Eigen::Infinity>();
    const BrakeOrbitShot shot = shooter.shoot(q0, tau_s, 1, ShotSensitivities::full);
    long reference_steps = 0, old_steps = 0;
    const Eigen::MatrixXd reference =
        test::dop853_monodromy(iiwa.system, iiwa.eq.q_rad, q0, tau_s, 1e-12, reference_steps);
    const Eigen::MatrixXd old = test::dop853_monodromy(iiwa.system, iiwa.eq.q_rad, q0, tau_s, 1e-9, old_steps);
    const double deviation = (shot.flow_jacobian - reference).cwiseAbs().maxCoeff();
    const double old_deviation = (old - reference).cwiseAbs().maxCoeff();
    std::printf("[ magnus ] A = %.2f rad: orbit %ld steps, Magnus %ld; DOP853 columns at 1e-9 %ld, at 1e-12 %ld; "
                "entries within %.1e (DOP853 at 1e-9: %.1e) of %.1e\n",
                amplitude_rad, shot.steps, shot.monodromy_steps, old_steps, reference_steps, deviation, old_deviation,
                reference.cwiseAbs().maxCoeff());
    // The shooter's columns at 1e-9 were within ~1e-7 relative of the reference; the Magnus monodromy must be at least
    // as close (measured: 6 to 11 times closer), on fewer evaluations of the Jacobian (3 per Magnus step, 12 per step).
    EXPECT_LT(deviation, old_deviation);
    EXPECT_LT(3 * shot.monodromy_steps, 12 * old_steps);
    // The multipliers (absolute, all 14 on or near the unit circle): within 1e-9, a tenth of what the stability
    // threshold (1e-6) and the branch test's phases need; the trivial pair (a Jordan block at +1, which splits as the
    // square root of any error) is left out.
    EXPECT_LT(test::multiplier_deviation(test::nontrivial_multipliers(shot.flow_jacobian),
                                         test::nontrivial_multipliers(reference)),
              1e-9);
  }
}

}  // namespace
}  // namespace nnm
