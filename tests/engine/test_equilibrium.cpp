// Equilibrium of the arm with locked motors, both ways round (physics.md 2), and the errors for equilibria that are not
// strict minima, outside the joint limits, or beyond what a spring can hold.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>

#include "engine/common/errors.hpp"
#include "engine/dynamics/rnea.hpp"
#include "engine/modes/equilibrium.hpp"
#include "engine/modes/locked_motor_arm.hpp"
#include "support/fixtures.hpp"
#include "support/test_constants.hpp"

namespace nnm {
namespace {

using test::kRad;

// The field and the message of the InputError that f throws.
template <class F>
std::pair<std::string, std::string> input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return {e.field(), e.what()};
  }
  ADD_FAILURE() << "no InputError";
  return {};
}

TEST(Equilibrium, RoundTripsOnTheDavidArmPresets) {
  const Robot robot = load_robot(test::david_dir() / "david_arm.json");
  for (const char* name : {"candidate 1", "candidate 2"}) {
    const Preset& preset = robot.preset(name);
    const ElasticArm arm = make_elastic_arm(robot, preset.sigma_rad);
    const Equilibrium from_link = equilibrium_from_link(arm, preset.q_eq_rad);
    EXPECT_EQ(from_link.q_rad, preset.q_eq_rad);
    // Independently: at (q_eq, theta_0) gravity and springs balance, g(q_eq) = psi(theta_0 - q_eq), to rounding of
    // torques of ~30 N m (1e-12 N m).
    Data data(arm.model());
    const Eigen::VectorXd g = gravity_torque<double>(arm.model(), data, from_link.q_rad);
    for (int i = 0; i < arm.dof(); ++i)
      EXPECT_NEAR(elastic_torque<double>(arm.elements[i], from_link.theta_rad(i) - from_link.q_rad(i)), g(i), 1e-12);
    // Back: Newton from theta_0 finds q_eq again; it stops at |dV/dq| < 1e-11 (N m) x scale, i.e. ~1e-12 rad.
    const Equilibrium from_motors = equilibrium_from_motors(arm, from_link.theta_rad);
    EXPECT_LT((from_motors.q_rad - preset.q_eq_rad).lpNorm<Eigen::Infinity>(), 1e-10) << name;
    EXPECT_NEAR(from_motors.potential_J, from_link.potential_J, 1e-9);
    // A strict minimum: V rises in every direction of a small sphere (0.01 rad: V rises by ~1e-2 J, rounding 1e-14).
    LockedMotorArm system(std::make_shared<const ElasticArm>(arm), from_link.theta_rad);
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd dq = 0.01 * Eigen::VectorXd::Random(arm.dof()).normalized();
      EXPECT_GT(system.potential(from_link.q_rad + dq), from_link.potential_J);
    }
  }
}

TEST(Equilibrium, RoundTripsFromMotorPositions) {
  const Robot robot = load_robot(test::david_dir() / "david_arm.json");
  const ElasticArm arm = make_elastic_arm(robot, Eigen::VectorXd::Constant(4, 7.0 * kRad));
  const Eigen::Vector4d theta0(0.2, 0.4, -0.3, 1.1);
  const Equilibrium from_motors = equilibrium_from_motors(arm, theta0);
  const Equilibrium from_link = equilibrium_from_link(arm, from_motors.q_rad);
  EXPECT_LT((from_link.theta_rad - theta0).lpNorm<Eigen::Infinity>(), 1e-10);
  EXPECT_GT((from_motors.q_rad - theta0).lpNorm<Eigen::Infinity>(), 1e-3);  // gravity deflects the springs
}

TEST(Equilibrium, RejectsAMaximumPointsOutsideTheLimitsAndSpringsTooWeak) {
  // Pendulum without spring, motors anywhere: hanging is the minimum, upright is a maximum.
  const Robot pendulum = load_robot(test::source_dir() / "tests/fixtures/pendulum.json");
  const ElasticArm free_arm = make_elastic_arm(pendulum, Eigen::VectorXd::Zero(1));
  EXPECT_NEAR(equilibrium_from_motors(free_arm, Eigen::VectorXd::Constant(1, 0.3)).q_rad(0), 0.0, 1e-12);
  auto [field, message] = input_error([&] { equilibrium_from_link(free_arm, Eigen::VectorXd::Constant(1, std::numbers::pi)); });
  EXPECT_EQ(field, "q_eq_deg");
  EXPECT_NE(message.find("not a strict minimum"), std::string::npos) << message;
  std::tie(field, message) = input_error([&] { equilibrium_from_link(free_arm, Eigen::VectorXd::Constant(1, 0.5)); });
  EXPECT_NE(message.find("no spring"), std::string::npos) << message;

  // David arm: shoulder_2 below its lower limit 0.
  const Robot robot = load_robot(test::david_dir() / "david_arm.json");
  const ElasticArm arm = make_elastic_arm(robot, Eigen::VectorXd::Constant(4, 5.0 * kRad));
  std::tie(field, message) = input_error([&] { equilibrium_from_link(arm, kRad * Eigen::Vector4d(-26, -5, 7.5, 79)); });
  EXPECT_EQ(field, "q_eq_deg");
  EXPECT_NE(message.find("shoulder_2"), std::string::npos) << message;
  EXPECT_NE(message.find("outside its limits"), std::string::npos) << message;

  // A 10 kg arm held horizontal needs 49 N m; the FSJ at sigma = 10 deg gives 32.6 N m at its 7.3 deg bound.
  const Robot heavy = load_robot(test::source_dir() / "tests/fixtures/fsj_pendulum.json");
  const ElasticArm stiff = make_elastic_arm(heavy, Eigen::VectorXd::Constant(1, 10.0 * kRad));
  std::tie(field, message) = input_error([&] { equilibrium_from_link(stiff, Eigen::VectorXd::Constant(1, 90.0 * kRad)); });
  EXPECT_NE(message.find("cannot hold"), std::string::npos) << message;
  std::tie(field, message) = input_error([&] { equilibrium_from_motors(stiff, Eigen::VectorXd::Constant(1, 90.0 * kRad), "theta_deg"); });
  EXPECT_EQ(field, "theta_deg");
  // Hanging at 30 deg it holds 24.5 N m within the bound, and both directions agree.
  const Equilibrium tilted = equilibrium_from_link(stiff, Eigen::VectorXd::Constant(1, 30.0 * kRad));
  EXPECT_NEAR(equilibrium_from_motors(stiff, tilted.theta_rad).q_rad(0), 30.0 * kRad, 1e-10);
}

}  // namespace
}  // namespace nnm
