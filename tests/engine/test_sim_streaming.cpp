// Streaming and cancellation of simulate(): frames reach the callback at the chosen rate of simulated time while the
// run goes on, in order and equal to the result's frames at shared times; cancel stops the run promptly.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "engine/modes/equilibrium.hpp"
#include "engine/sim/simulate.hpp"
#include "support/david_arm.hpp"

namespace nnm {
namespace {

using test::david_arm;

// Motors held 0.1 rad off theta_0 on the first shoulder joint: the arm swings to its new rest position.
SimulationRequest hold_request(double duration_s) {
  SimulationRequest request = test::candidate_1_pd_hold(duration_s);
  const Eigen::VectorXd theta_0 =
      equilibrium_from_link(make_elastic_arm(david_arm(), request.setup.sigma_rad), *request.setup.q_eq_rad).theta_rad;
  request.controller.hold_theta_d_rad = {theta_0(0) + 0.1, theta_0(1), theta_0(2), theta_0(3)};
  return request;
}

TEST(Streaming, FramesAtTheChosenRate) {
  std::vector<SimulationFrame> streamed;
  SimulationCallbacks callbacks;
  callbacks.frame_rate_Hz = 30.0;
  callbacks.on_frame = [&](const SimulationFrame& f) { streamed.push_back(f); };
  const SimulationResult result = simulate(david_arm(), hold_request(1.0), callbacks);
  // t = 0, 1/30, .., 30/30: 31 frames, in order.
  ASSERT_EQ(streamed.size(), 31u);
  for (std::size_t k = 0; k < streamed.size(); ++k) EXPECT_NEAR(streamed[k].t_s, k / 30.0, 1e-12);
  // At t = 0 and t = 1 (shared with the 100 Hz result) the streamed frame is the result's.
  EXPECT_EQ(streamed.front().q_rad, result.frames.front().q_rad);
  EXPECT_NEAR((streamed.back().q_rad - result.frames.back().q_rad).norm(), 0.0, 1e-12);
  EXPECT_NEAR(streamed.back().energy_J, result.frames.back().energy_J, 1e-12);
  // The set point is static: the shoulder settles toward it (the motor at 0.1 rad off, the link following).
  EXPECT_GT(result.frames.back().theta_rad(0) - result.setup.theta_0_rad(0), 0.09);
}

TEST(Streaming, CancelStopsTheRun) {
  double last_t = 0.0;
  SimulationCallbacks callbacks;
  callbacks.frame_rate_Hz = 100.0;
  callbacks.on_frame = [&](const SimulationFrame& f) { last_t = f.t_s; };
  callbacks.cancelled = [&] { return last_t >= 0.5; };
  const SimulationResult result = simulate(david_arm(), hold_request(10.0), callbacks);
  EXPECT_EQ(result.stop_reason, SimulationStopReason::cancelled);
  // Polled at every output time (100 Hz here): stops at the first after 0.5 s.
  EXPECT_NEAR(result.end_time_s, 0.5, 0.011);
  EXPECT_LT(result.frames.size(), 60u);
}

}  // namespace
}  // namespace nnm
