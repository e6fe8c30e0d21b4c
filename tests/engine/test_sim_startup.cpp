// Start-up on a mode (study 4.1.1, Fig. 4.2 and 4.3; physics.md 3.4): from rest at the equilibrium, ESP regulation
// brings candidate 2's link to the start point q+ on the generator, the motors return to theta_0 by the PD at the
// switch and link-side damping regulation then holds E near E_d.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/sim/simulate.hpp"
#include "support/fixtures.hpp"

namespace nnm {
namespace {

TEST(Startup, ThenLinkDampingRegulationConvergesToTheTargetEnergy) {
  const Robot robot = load_robot(test::david_dir() / "david_arm.json");
  const Preset& preset = robot.preset("candidate 2");
  SimulationRequest request;
  request.setup.sigma_rad = preset.sigma_rad;
  request.setup.q_eq_rad = preset.q_eq_rad;
  request.startup = StartupParams{};  // ramp 1 s, switch at 2 s
  request.controller.params = LinkDampingRegulationParams{0.2, MotorHoldKind::pd};
  request.controller.target = ModeTarget{1, 2.0};
  request.duration_s = 10.0;
  request.sample_rate_Hz = 200.0;
  const SimulationResult result = simulate(robot, request, {});
  ASSERT_EQ(result.stop_reason, SimulationStopReason::completed) << result.stop_message;

  ASSERT_EQ(result.events.size(), 1u);
  EXPECT_EQ(result.events.front().kind, SimulationEventKind::controller_switch);
  EXPECT_NEAR(result.events.front().t_s, 2.0, 1e-9);
  // At the switch the link rests at the start point: ESP regulation is exact on the model, up to CVODE's tolerances.
  const SimulationFrame& at_switch = result.frames[400];
  ASSERT_NEAR(at_switch.t_s, 2.0, 1e-12);
  EXPECT_LT((at_switch.q_rad - result.setup.q_plus_rad).norm(), 1e-5);
  EXPECT_LT(at_switch.qd_rad_s.norm(), 1e-4);
  // Then within 0.15 J of E_d (study: an oscillating steady-state error of about 0.15 J; measured -0.11 .. -0.08 J).
  const SimulationMetrics& m = result.metrics;
  EXPECT_GT(m.energy_error_ss_min_J, -0.15);
  EXPECT_LT(m.energy_error_ss_max_J, 0.15);
  // The motors are back at theta_0 but for the PD's small reaction to the spring (|theta - theta_0| < 0.01 rad).
  EXPECT_LT((result.frames.back().theta_rad - result.setup.theta_0_rad).cwiseAbs().maxCoeff(), 0.01);
}

}  // namespace
}  // namespace nnm
