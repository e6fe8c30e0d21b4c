// Events by root finding: joint-limit crossings are reported (reached / left, in turn, each bracketing a real
// excursion) and an elastic element at its deflection bound is a hard stop exactly there, not an overshoot. Candidate
// 1's second mode, whose generator ends at the lower limit of shoulder_2, released above that with d = -0.1.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/plant/elastic_arm.hpp"
#include "engine/sim/simulate.hpp"
#include "support/fixtures.hpp"

namespace nnm {
namespace {

TEST(Events, JointLimitsAreReportedAndTheDeflectionBoundStopsTheRun) {
  const Robot robot = load_robot(test::david_dir() / "david_arm.json");
  const Preset& preset = robot.preset("candidate 1");
  SimulationRequest request;
  request.setup.sigma_rad = preset.sigma_rad;
  request.setup.q_eq_rad = preset.q_eq_rad;
  request.initial.kind = InitialState::Kind::on_generator;
  request.initial.mode = {2, 3.5};
  request.controller.params = FreeReleaseParams{-0.1, MotorHoldKind::locked};
  request.duration_s = 5.0;
  request.sample_rate_Hz = 200.0;
  const SimulationResult result = simulate(robot, request, {});

  const int shoulder_2 = robot.rigid.body_index_of_joint("shoulder_2");
  const double lower = robot.rigid.bodies[shoulder_2].lower;
  int reached = 0, left = 0;
  for (std::size_t k = 0; k + 1 < result.events.size(); ++k) {
    const SimulationEvent& e = result.events[k];
    if (e.kind != SimulationEventKind::joint_limit_reached) continue;
    ++reached;
    ASSERT_EQ(e.joint, shoulder_2);
    const SimulationEvent& next = result.events[k + 1];
    if (next.kind != SimulationEventKind::joint_limit_left) continue;
    ++left;
    // Every frame strictly inside the excursion is below the limit, and at least one lies inside it.
    int inside = 0;
    for (const SimulationFrame& f : result.frames)
      if (f.t_s > e.t_s + 1e-9 && f.t_s < next.t_s - 1e-9) {
        EXPECT_LT(f.q_rad(shoulder_2), lower);
        ++inside;
      }
    EXPECT_GT(inside, 0);
  }
  EXPECT_GE(reached, 3);
  EXPECT_GE(left, reached - 1);

  // The growing motion ends at shoulder_2's deflection bound: the run stops there, the last frame on the bound.
  ASSERT_EQ(result.stop_reason, SimulationStopReason::deflection_bound) << result.stop_message;
  ASSERT_FALSE(result.events.empty());
  EXPECT_EQ(result.events.back().kind, SimulationEventKind::deflection_bound);
  const SimulationFrame& last = result.frames.back();
  EXPECT_DOUBLE_EQ(last.t_s, result.events.back().t_s);
  const int joint = result.events.back().joint;
  const double phi = last.theta_rad(joint) - last.q_rad(joint);
  const DeflectionBound bound = make_elastic_arm(robot, preset.sigma_rad).deflection_bounds[joint];
  // The root is located to CVODE's root tolerance (about 1e-12 s, |phi'| < 10 rad/s): on the bound to 1e-9 rad.
  EXPECT_NEAR(phi, phi > 0.0 ? bound.upper_rad : bound.lower_rad, 1e-9);
  for (const SimulationFrame& f : result.frames)
    for (int i = 0; i < 4; ++i) ASSERT_LE(std::abs(f.theta_rad(i) - f.q_rad(i)), std::abs(phi) + 1e-9) << "t " << f.t_s;
}

}  // namespace
}  // namespace nnm
