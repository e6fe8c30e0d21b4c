// The other controller laws against closed forms: the non-modal baseline's motor trajectory for a linear-spring
// pendulum, the C^4 start-up ramp, psi^-1 beyond the FSJ bound, the PD's static torque against the exact static
// configuration, and the Energy Pumping offset's direction and size.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "engine/control/energy_pumping.hpp"
#include "engine/control/link_damping_regulation.hpp"
#include "engine/control/motor_pd.hpp"
#include "engine/control/non_modal.hpp"
#include "engine/control/spring_inverse.hpp"
#include "engine/control/startup.hpp"
#include "engine/modes/equilibrium.hpp"
#include "support/fixtures.hpp"
#include "support/test_constants.hpp"

namespace nnm {
namespace {

using test::kPi;

Robot linear_spring_pendulum() {
  const std::filesystem::path dir = test::process_scratch_dir("control_laws");
  const std::filesystem::path model = dir / "linear_pendulum.json";
  std::ofstream(model) << R"({"name": "linear pendulum", "urdf": ")"
                       << (test::source_dir() / "tests" / "fixtures" / "pendulum.urdf").string()
                       << R"(", "joints": ["swing"], "elastic": {"default": {"type": "linear", "k": 30}},
                           "sigma_deg": 0, "motor_inertia": 0.1, "friction": {"motor": 0.2, "link": 0.05},
                           "motor_pd": {"kp": 100, "kd": 1}, "tcp": {"name": "tip", "link": "rod", "xyz": [0, 0, -1]}})";
  return load_robot(model);
}

TEST(NonModal, LinearSpringPendulumMotorTrajectory) {
  // q_r = c + A cos(w t); rigid torque tau = I q_r'' + m g d sin q_r + D_l q_r'; theta_d = q_r + tau / k.
  const Robot robot = linear_spring_pendulum();
  const ElasticArm arm = make_elastic_arm(robot, robot.sigma_default_rad);
  const double I = 0.32, mgd = 1.2 * 9.81 * 0.5, k = 30.0, B = 0.1, D_m = 0.2, D_l = 0.05, T = 0.8;
  const Eigen::VectorXd q_plus = Eigen::VectorXd::Constant(1, 0.4), q_minus = Eigen::VectorXd::Constant(1, -0.2);
  NonModal baseline(&arm, q_plus, q_minus, T, MotorPd{Eigen::VectorXd::Constant(1, 100), Eigen::VectorXd::Constant(1, 1)},
                    Eigen::VectorXd::Constant(1, B), Eigen::VectorXd::Constant(1, D_m), Eigen::VectorXd::Constant(1, D_l));
  const double c = 0.1, A = 0.3, w = 2 * kPi / T;
  for (double t : {0.0, 0.13, 0.37, 0.61}) {
    const double q = c + A * std::cos(w * t), q1 = -A * w * std::sin(w * t), q2 = -A * w * w * std::cos(w * t),
                 q3 = A * w * w * w * std::sin(w * t), q4 = A * w * w * w * w * std::cos(w * t);
    const double tau = I * q2 + mgd * std::sin(q) + D_l * q1;
    const double tau1 = I * q3 + mgd * std::cos(q) * q1 + D_l * q2;
    const double tau2 = I * q4 + mgd * (std::cos(q) * q2 - std::sin(q) * q1 * q1) + D_l * q3;
    const NonModalReference& r = baseline.reference(t);
    // Closed form against jets through RNEA and psi^-1: rounding of terms of size 10.
    EXPECT_NEAR(r.q_r_rad(0), q, 1e-14);
    EXPECT_NEAR(r.theta_d_rad(0), q + tau / k, 1e-13);
    EXPECT_NEAR(r.theta_d_d1_rad_s(0), q1 + tau1 / k, 1e-12);
    EXPECT_NEAR(r.feedforward_Nm(0), tau + B * (q2 + tau2 / k) + D_m * (q1 + tau1 / k), 1e-11);
  }
}

TEST(SmoothRamp, NinthDegreeSmoothstep) {
  const SmoothRamp ramp{Eigen::Vector2d(1.0, -1.0), Eigen::Vector2d(3.0, 0.0), 2.0};
  Eigen::MatrixXd d(2, 5);
  // Midpoint: s = 1/2 by symmetry, s' = 630 x^4 (1 - x)^4 = 630/256; s'' = 2520 x^3 (1 - x)^3 (1 - 2x) = 0 and the
  // third derivative 2520 x^3 (1 - x)^3 (-2) = -2520/32; each per unit x, times 1/T^k.
  ramp.evaluate(1.0, d);
  EXPECT_NEAR(d(0, 0), 2.0, 1e-15);
  EXPECT_NEAR(d(1, 0), -0.5, 1e-15);
  EXPECT_NEAR(d(0, 1), 2.0 * 630.0 / 256.0 / 2.0, 1e-13);
  EXPECT_NEAR(d(0, 2), 0.0, 1e-12);
  EXPECT_NEAR(d(0, 3), 2.0 * (-2520.0 / 32.0) / 8.0, 1e-11);
  // Ends: the set points with every derivative up to the 4th zero (C^4 joins to rest).
  for (double t : {0.0, 2.0, 5.0}) {
    ramp.evaluate(t, d);
    EXPECT_NEAR(d(0, 0), t == 0.0 ? 1.0 : 3.0, 1e-15);
    EXPECT_EQ(d.rightCols(4).norm(), 0.0);
  }
  ramp.evaluate(1e-3, d);  // just inside: s^(4) ~ 126 * 120 x / T^4, small but not zero
  EXPECT_GT(std::abs(d(0, 4)), 0.0);
}

TEST(SpringInverse, BeyondTheFsjBoundOnItsContinuation) {
  const Robot robot = load_robot(test::david_dir() / "david_arm.json");
  const ElasticArm arm = make_elastic_arm(robot, robot.sigma_default_rad);
  const ElasticElement& fsj = arm.elements[0];
  const double bound = elastic_deflection_bound(fsj).upper_rad;
  for (double phi : {-1.5 * bound, -0.5 * bound, 0.0, 0.9 * bound, 1.2 * bound, 2.0 * bound}) {
    const double tau = elastic_torque(fsj, phi);
    EXPECT_NEAR(spring_deflection_for_torque(fsj, tau), phi, 1e-13) << "phi " << phi;
  }
  // psi^-1 jets against the cubic's closed form: e' = tau' / psi'(e), e'' = (tau'' - psi''(e) e'^2) / psi'(e).
  const SpringLocal local = spring_local(fsj, 0.1);
  const FsjElement& f = std::get<FsjElement>(fsj);
  EXPECT_NEAR(local.stiffness_Nm_rad, f.R * f.a * f.x0 + 1.5 * f.R * f.a * f.a * 0.01, 1e-9);
  EXPECT_NEAR(local.curvature_Nm_rad2, 3.0 * f.R * f.a * f.a * 0.1, 1e-9);
  const SpringInverseJet jet = spring_inverse_jet(fsj, local.torque_Nm, 20.0, -300.0);
  EXPECT_NEAR(jet.e_rad, 0.1, 1e-14);
  EXPECT_NEAR(jet.e_d1_rad_s, 20.0 / local.stiffness_Nm_rad, 1e-14);
  EXPECT_NEAR(jet.e_d2_rad_s2, (-300.0 - local.curvature_Nm_rad2 * jet.e_d1_rad_s * jet.e_d1_rad_s) /
                                   local.stiffness_Nm_rad, 1e-12);
}

TEST(StaticTorque, FirstOrderAgainstTheExactStaticConfiguration) {
  // psi(theta_d - q_s(theta_d)) for motors moved by delta from theta_0 of candidate 2: exact at delta = 0, and the
  // first-order model's error shrinks as delta^2 (a factor 100 between delta and delta / 10, within 20%).
  const Robot robot = load_robot(test::david_dir() / "david_arm.json");
  const Preset& preset = robot.preset("candidate 2");
  const ElasticArm arm = make_elastic_arm(robot, preset.sigma_rad);
  const Equilibrium eq = equilibrium_from_link(arm, preset.q_eq_rad);
  const StaticTorque model = static_torque_about(arm, eq.q_rad, eq.theta_rad);
  const auto exact = [&](const Eigen::VectorXd& theta_d) {
    const Equilibrium held = equilibrium_from_motors(arm, theta_d);
    Eigen::VectorXd tau(4);
    for (int i = 0; i < 4; ++i) tau(i) = elastic_torque(arm.elements[i], theta_d(i) - held.q_rad(i));
    return tau;
  };
  EXPECT_LT((model.at<double>(eq.theta_rad) - exact(eq.theta_rad)).norm(), 1e-9);
  Eigen::VectorXd direction(4);
  direction << 1.0, -0.5, 0.3, 0.8;
  const double error_big = (model.at<double>(eq.theta_rad + 0.02 * direction) - exact(eq.theta_rad + 0.02 * direction)).norm();
  const double error_small = (model.at<double>(eq.theta_rad + 0.002 * direction) - exact(eq.theta_rad + 0.002 * direction)).norm();
  EXPECT_GT(error_big, 0.0);
  EXPECT_NEAR(error_big / error_small, 100.0, 20.0);
}

TEST(EnergyPumping, OffsetPushesWithTheMotionWhenEnergyIsLow) {
  // Below E_d, moving along +Dq: theta_d = theta_0 + eps tanh(2 |E - E_d|) tanh(Dq^T q' / v_s) Dq, so the spring
  // torque psi(theta - q) grows along the motion and psi^T theta' > 0 as the motors follow. Above E_d: the opposite.
  const int n = 2;
  const Eigen::Vector2d dq(0.2, -0.1), theta_0(0.5, 0.3);
  const MotorPd pd{Eigen::Vector2d(1000.0, 1000.0), Eigen::Vector2d(0.0, 0.0)};
  const StaticTorque no_static{theta_0, Eigen::Vector2d::Zero(), Eigen::Matrix2d::Zero()};
  const EnergyPumping ep(0.05, 0.05, 2.0, dq, theta_0, no_static, pd);
  ControlContext<double> c(n);
  c.q.setZero();
  c.theta = theta_0;
  c.thetad.setZero();
  c.qd = 3.0 * dq;  // Dq^T q' = 0.15 = 3 v_s
  for (double energy : {1.5, 2.5}) {
    c.energy_J = energy;
    // With Kp = 1000 and theta = theta_0, u / Kp is the offset itself.
    const Eigen::VectorXd offset = ep.motor_input<double>(c) / 1000.0;
    const double expected = -0.05 * std::tanh(2.0 * (energy - 2.0)) * std::tanh(3.0);
    EXPECT_NEAR((offset - expected * dq).norm(), 0.0, 1e-15);
    EXPECT_EQ(offset.dot(dq) > 0.0, energy < 2.0);
  }
  // The link-damping law: d = K_E tanh(2 (E - E_d)) injects (d < 0) below E_d.
  const LinkDampingRegulation ldr(0.2, 2.0, std::nullopt);
  c.energy_J = 1.5;
  EXPECT_NEAR(*ldr.link_damping<double>(c), 0.2 * std::tanh(-1.0), 1e-15);
}

}  // namespace
}  // namespace nnm
