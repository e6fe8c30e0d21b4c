// The Magnus integrator of the monodromy (issue 10) against an exact solution of a slowly varying, fast oscillating
// linear system, and the shooter's monodromy against DOP853's variational columns along the iiwa's slow orbit.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cstdio>
#include <numbers>
#include <unsupported/Eigen/MatrixFunctions>

#include "engine/modes/brake_orbit_shooter.hpp"
#include "engine/modes/dormand_prince_853.hpp"
#include "engine/modes/equilibrium.hpp"
#include "engine/modes/floquet.hpp"
#include "engine/modes/linear_modes.hpp"
#include "engine/modes/locked_motor_arm.hpp"
#include "engine/modes/magnus_integrator.hpp"
#include "support/fixtures.hpp"

namespace nnm {
namespace {

// A(t) = exp(t W) B exp(-t W) has S(t) = exp(t W) exp(t (B - W)) (then S' = W S + exp(t W) (B - W) exp(-t W) S =
// A S): B two oscillators, slow (2 rad/s) and fast (omega_fast), W a slow rotation (0.7 rad/s) mixing them.
struct RotatingOscillators {
  explicit RotatingOscillators(double omega_fast_rad_s) {
    B.setZero();
    B(0, 2) = B(1, 3) = 1.0;
    B(2, 0) = -4.0;
    B(3, 1) = -omega_fast_rad_s * omega_fast_rad_s;
    W.setZero();
    W(0, 1) = W(2, 3) = 0.7;
    W(1, 0) = W(3, 2) = -0.7;
  }
  Eigen::Matrix4d A(double t) const { return (t * W).exp() * B * (-t * W).exp(); }
  Eigen::Matrix4d S(double t) const { return (t * W).exp() * (t * (B - W)).exp(); }
  Eigen::Matrix4d B, W;
};

TEST(MagnusIntegrator, FollowsAFastOscillationOnSlowlyRotatingCoefficients) {
  const double t_end_s = 1.5;
  for (const double omega_fast : {30.0, 300.0}) {
    const RotatingOscillators system(omega_fast);
    MagnusIntegrator magnus(4, [&](double t, Eigen::MatrixXd& A) { A = system.A(t); });
    const Eigen::Matrix4d exact = system.S(t_end_s);
    const Eigen::MatrixXd S = magnus.fundamental_matrix(t_end_s, 0.1, 1e-9);
    std::printf("[ magnus ] omega_fast %.0f rad/s: %ld steps, error %.1e (|S| %.1e)\n", omega_fast, magnus.steps(),
                (S - exact).cwiseAbs().maxCoeff(), exact.cwiseAbs().maxCoeff());
    // Local errors within 1e-9 in the balanced entries over up to a few thousand steps; the fast block's velocity
    // entries are omega times larger: 1e-7 omega bounds the global error of every entry.
    EXPECT_LT((S - exact).cwiseAbs().maxCoeff(), 1e-7 * omega_fast);
  }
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

// DOP853 with the 2n variational columns inside its error test at sensitivity_tol: the monodromy as it was computed
// before issue 10.
Eigen::MatrixXd dop853_monodromy(ConservativeSystem& system, const Eigen::VectorXd& q_ref, const Eigen::VectorXd& q0,
                                 double tau_s, double sensitivity_tol, long& steps) {
  const int n = system.dof();
  Eigen::VectorXd q(n), qdd(n);
  Eigen::MatrixXd dq(n, n), dv(n, n);
  const auto rhs = [&](const Eigen::MatrixXd& Y, Eigen::MatrixXd& dY) {
    q = q_ref + Y.col(0).head(n);
    system.acceleration_derivatives(q, Y.col(0).tail(n), qdd, dq, dv);
    dY.col(0) << Y.col(0).tail(n), qdd;
    dY.rightCols(2 * n).topRows(n) = Y.rightCols(2 * n).bottomRows(n);
    dY.rightCols(2 * n).bottomRows(n) = dq * Y.rightCols(2 * n).topRows(n) + dv * Y.rightCols(2 * n).bottomRows(n);
  };
  const auto state_rhs = [&](const Eigen::VectorXd& y, Eigen::VectorXd& dy) {
    q = q_ref + y.head(n);
    dy << y.tail(n), system.acceleration(q, y.tail(n));
  };
  DormandPrince853 integrator(2 * n, 1 + 2 * n, rhs, state_rhs);
  DormandPrinceTolerances tolerances;  // the shooter's: rtol 1e-12, absolute to the amplitude and A pi / tau
  const double amplitude = (q0 - q_ref).lpNorm<Eigen::Infinity>();
  tolerances.atol.resize(2 * n);
  tolerances.atol << Eigen::VectorXd::Constant(n, 1e-12 * amplitude),
      Eigen::VectorXd::Constant(n, 1e-12 * amplitude * std::numbers::pi / tau_s);
  tolerances.sensitivity_tol = sensitivity_tol;
  Eigen::MatrixXd Y0 = Eigen::MatrixXd::Zero(2 * n, 1 + 2 * n), outputs;
  Y0.col(0).head(n) = q0 - q_ref;
  Y0.rightCols(2 * n).setIdentity();
  integrator.integrate(Y0, tau_s, tolerances, Eigen::VectorXd(), outputs);
  steps = integrator.steps();
  return integrator.state().rightCols(2 * n);
}

// Issue 10's stiff, light wrist along the slowest mode's half period (2.4 Hz; the wrist at 51 Hz): the Magnus
// monodromy on the plain shot's orbit against DOP853's columns at 1e-12 (1e3 times tighter than the shooter's were).
TEST(MagnusIntegrator, TheIiwasSlowMonodromyAgreesWithDop853sColumns) {
  LockedIiwa iiwa;
  const LinearMode& slow = iiwa.modes.front();
  ASSERT_GT(iiwa.modes.back().omega_rad_s, 20.0 * slow.omega_rad_s);
  const double tau_s = std::numbers::pi / slow.omega_rad_s;
  BrakeOrbitShooter shooter(iiwa.system, iiwa.eq.q_rad, 1e-12);
  for (const double amplitude_rad : {0.01, 0.2}) {
    const Eigen::VectorXd q0 = iiwa.eq.q_rad + amplitude_rad * slow.shape / slow.shape.lpNorm<Eigen::Infinity>();
    const BrakeOrbitShot shot = shooter.shoot(q0, tau_s, 1, ShotSensitivities::full);
    long reference_steps = 0, old_steps = 0;
    const Eigen::MatrixXd reference = dop853_monodromy(iiwa.system, iiwa.eq.q_rad, q0, tau_s, 1e-12, reference_steps);
    const Eigen::MatrixXd old = dop853_monodromy(iiwa.system, iiwa.eq.q_rad, q0, tau_s, 1e-9, old_steps);
    const double deviation = (shot.flow_jacobian - reference).cwiseAbs().maxCoeff();
    const double old_deviation = (old - reference).cwiseAbs().maxCoeff();
    std::printf("[ magnus ] A = %.2f rad: orbit %ld steps, Magnus %ld; DOP853 columns at 1e-9 %ld, at 1e-12 %ld; "
                "entries within %.1e (DOP853 at 1e-9: %.1e) of %.1e\n",
                amplitude_rad, shot.steps, shot.monodromy_steps, old_steps, reference_steps, deviation, old_deviation,
                reference.cwiseAbs().maxCoeff());
    // The shooter's columns at 1e-9 were within ~1e-7 relative of the reference; the Magnus monodromy must be at least
    // as close (measured: ~100 times closer), on fewer evaluations of the Jacobian (3 per Magnus step, 12 per step).
    EXPECT_LT(deviation, old_deviation);
    EXPECT_LT(3 * shot.monodromy_steps, 12 * old_steps);
    // The multipliers (absolute, all 14 on or near the unit circle): within 1e-9, a tenth of what the stability
    // threshold (1e-6) and the branch test's phases need; the trivial pair (a Jordan block at +1, which splits as the
    // square root of any error) is left out.
    const auto nontrivial = [](std::vector<std::complex<double>> mu) {
      for (int k = 0; k < 2; ++k)
        mu.erase(std::min_element(mu.begin(), mu.end(),
                                  [](auto a, auto b) { return std::abs(a - 1.0) < std::abs(b - 1.0); }));
      return mu;
    };
    const std::vector<std::complex<double>> mu = nontrivial(brake_orbit_floquet_multipliers(shot.flow_jacobian));
    const std::vector<std::complex<double>> mu_ref = nontrivial(brake_orbit_floquet_multipliers(reference));
    for (const std::complex<double>& m : mu) {
      double nearest = 1e300;
      for (const std::complex<double>& r : mu_ref) nearest = std::min(nearest, std::abs(m - r));
      EXPECT_LT(nearest, 1e-9) << "mu = " << m;
    }
  }
}

}  // namespace
}  // namespace nnm
