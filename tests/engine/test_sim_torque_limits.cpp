// Torque limits on the motor input (issue 14): a saturated input is exactly the limit, its begin and end are events
// found by root finding, the metrics count them, and the arm settles where the closed form says. The FSJ pendulum
// (10 kg, centre of mass 0.5 m below the joint: gravity torque m g l sin q, m g l = 49.05 N m) held by the motor PD.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "engine/plant/elastic_arm.hpp"
#include "engine/sim/simulate.hpp"
#include "support/fixtures.hpp"

namespace nnm {
namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;
constexpr double kGravityTorqueScale_Nm = 10.0 * 9.81 * 0.5;  // m g l

// At rest at q = 0 (theta_0 = 0), the PD holding theta_d, with the link friction D_l given (the motor's D_m = 20).
SimulationRequest pendulum_hold(const Robot& robot, double theta_d_rad, double limit_Nm, double link_friction_Nms_rad) {
  SimulationRequest request;
  request.setup.sigma_rad = robot.sigma_default_rad;
  request.setup.q_eq_rad = Eigen::VectorXd::Zero(1);
  request.controller.params = PdHoldParams{};
  request.controller.hold_theta_d_rad = {theta_d_rad};
  request.friction.motor_Nms_rad = Eigen::VectorXd::Constant(1, 20.0);
  request.friction.link_Nms_rad = Eigen::VectorXd::Constant(1, link_friction_Nms_rad);
  request.torque_limit_Nm = Eigen::VectorXd::Constant(1, limit_Nm);
  request.duration_s = 8.0;
  request.sample_rate_Hz = 200.0;
  return request;
}

Robot fsj_pendulum() { return load_robot(test::source_dir() / "tests" / "fixtures" / "fsj_pendulum.json"); }

TEST(TorqueLimits, SaturatedHoldSettlesWhereTheLimitBalancesGravity) {
  const Robot robot = fsj_pendulum();
  const double limit_Nm = 10.0;  // the hold at 30 deg needs about 20 N m
  // Saturated, motor and link swing together under the constant L: D_m + D_l = 22 against I + B = 3 kg m^2 and the
  // stiffness m g l cos q = 48 N m/rad damps that swing at about 22 / (2 * 3) = 3.7 /s, e^-29 in 8 s.
  const SimulationRequest request = pendulum_hold(robot, 30.0 * kRadPerDeg, limit_Nm, 2.0);
  const SimulationResult result = simulate(robot, request, {});
  ASSERT_EQ(result.stop_reason, SimulationStopReason::completed) << result.stop_message;
  // The PD asks for about 8000 * 0.25 N m throughout: saturated from t = 0 to the end, the input exactly the limit.
  ASSERT_FALSE(result.events.empty());
  EXPECT_EQ(result.events.front().kind, SimulationEventKind::saturation_begin);
  EXPECT_EQ(result.events.front().t_s, 0.0);
  for (const SimulationEvent& e : result.events) EXPECT_NE(e.kind, SimulationEventKind::saturation_end) << e.message;
  for (const SimulationFrame& f : result.frames) ASSERT_EQ(f.u_Nm(0), limit_Nm) << "t = " << f.t_s;
  EXPECT_EQ(result.metrics.saturation_count(0), 1);
  EXPECT_DOUBLE_EQ(result.metrics.saturated_time_s(0), request.duration_s);
  // At rest the motor gives L = psi(theta - q) (2) and the link balances it against gravity (1): m g l sin q = L.
  const SimulationFrame& last = result.frames.back();
  const ElasticArm arm = make_elastic_arm(robot, request.setup.sigma_rad);
  EXPECT_NEAR(std::abs(last.q_rad(0)), std::asin(limit_Nm / kGravityTorqueScale_Nm), 1e-6);
  EXPECT_GT(last.q_rad(0), 0.0);  // towards theta_d
  EXPECT_NEAR(elastic_torque(arm.elements[0], last.theta_rad(0) - last.q_rad(0)), limit_Nm, 1e-5);
  EXPECT_NEAR(last.thetad_rad_s(0), 0.0, 1e-6);
}

TEST(TorqueLimits, TransientSaturationEndsAndTheHoldReachesItsSetPoint) {
  const Robot robot = fsj_pendulum();
  const double limit_Nm = 30.0;  // the hold at 10 deg needs about 6 N m at rest, the step asks for 1400 N m
  // Unsaturated, the link swings against a motor the PD holds still: only D_l damps it, at D_l / (2 I) = 20 / 5.4 =
  // 3.7 /s, e^-30 in 8 s (the model's D_l = 0.1 would keep 5 % of the swing).
  const SimulationRequest request = pendulum_hold(robot, 10.0 * kRadPerDeg, limit_Nm, 20.0);
  const SimulationResult result = simulate(robot, request, {});
  ASSERT_EQ(result.stop_reason, SimulationStopReason::completed) << result.stop_message;
  // Begin and end alternate, every interval has positive length and the metrics sum them.
  double open_since = -1.0, saturated_s = 0.0;
  int begins = 0;
  std::vector<std::pair<double, double>> intervals;
  for (const SimulationEvent& e : result.events) {
    if (e.kind == SimulationEventKind::saturation_begin) {
      ASSERT_LT(open_since, 0.0) << e.message;
      open_since = e.t_s;
      ++begins;
    } else if (e.kind == SimulationEventKind::saturation_end) {
      ASSERT_GE(open_since, 0.0) << e.message;
      EXPECT_GT(e.t_s, open_since);
      intervals.emplace_back(open_since, e.t_s);
      saturated_s += e.t_s - open_since;
      open_since = -1.0;
    }
  }
  ASSERT_GE(begins, 1);
  EXPECT_LT(open_since, 0.0) << "the hold ends unsaturated";
  EXPECT_EQ(result.metrics.saturation_count(0), begins);
  EXPECT_NEAR(result.metrics.saturated_time_s(0), saturated_s, 1e-12);
  EXPECT_LT(saturated_s, 1.0);
  // Never beyond the limit; at it (either sign) inside an interval.
  for (const SimulationFrame& f : result.frames) {
    EXPECT_LE(std::abs(f.u_Nm(0)), limit_Nm) << "t = " << f.t_s;
    for (const auto& [begin_s, end_s] : intervals)
      if (f.t_s > begin_s && f.t_s < end_s) {
        EXPECT_EQ(std::abs(f.u_Nm(0)), limit_Nm) << "t = " << f.t_s;
      }
  }
  // Unsaturated at the end: the hold's static point, theta = theta_d and psi(theta_d - q) = m g l sin q.
  const SimulationFrame& last = result.frames.back();
  const ElasticArm arm = make_elastic_arm(robot, request.setup.sigma_rad);
  EXPECT_NEAR(last.theta_rad(0), 10.0 * kRadPerDeg, 1e-6);
  EXPECT_NEAR(elastic_torque(arm.elements[0], last.theta_rad(0) - last.q_rad(0)),
              kGravityTorqueScale_Nm * std::sin(last.q_rad(0)), 1e-5);
}

}  // namespace
}  // namespace nnm
