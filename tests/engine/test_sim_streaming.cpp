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

// Issue f-sim 4: a duration off the sample grid (0.25 s at 10 Hz) ends with a frame at t = duration, the integrated
// final state: equal to the last frame of the same run at 4 Hz, where 0.25 s is on the grid (the frames do not change
// the integrator's steps, and at a step's end the interpolated signals are the evaluated ones).
TEST(Streaming, ADurationOffTheGridEndsWithAFrameAtTheDuration) {
  SimulationRequest request = hold_request(0.25);
  request.sample_rate_Hz = 10.0;
  const SimulationResult off_grid = simulate(david_arm(), request, {});
  request.sample_rate_Hz = 4.0;
  const SimulationResult on_grid = simulate(david_arm(), request, {});
  ASSERT_EQ(off_grid.frames.size(), 4u);  // 0, 0.1, 0.2, 0.25
  ASSERT_EQ(on_grid.frames.size(), 2u);   // 0, 0.25
  EXPECT_EQ(off_grid.frames.back().t_s, 0.25);
  EXPECT_EQ(off_grid.end_time_s, 0.25);
  EXPECT_EQ(off_grid.stop_reason, SimulationStopReason::completed);
  // Both are the integrator's state at its stop time; only the rounding of the interpolation at its end differs.
  EXPECT_NEAR((off_grid.frames.back().q_rad - on_grid.frames.back().q_rad).norm(), 0.0, 1e-12);
  EXPECT_NEAR(off_grid.metrics.final_energy_J, on_grid.metrics.final_energy_J, 1e-12);
  EXPECT_EQ(off_grid.metrics.final_energy_J, off_grid.frames.back().energy_J);
  // The arm moves: the frame at 0.2 s is not the final state (the old last frame).
  EXPECT_GT(std::abs(off_grid.frames[2].energy_J - off_grid.frames.back().energy_J), 1e-6);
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
