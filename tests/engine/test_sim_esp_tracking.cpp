// ESP tracking of a mode (study 4.2, physics.md 3.6) on candidate 2's lowest mode: from rest at the equilibrium, with
// the study's friction, the link converges onto the Fourier reference and stays within 0.005 rad of it; started on the
// mode with the exact model and no friction it keeps theta = theta_0 (along an exact mode the springs do the work).
#include <gtest/gtest.h>

#include <cmath>

#include "engine/sim/run_scenario.hpp"
#include "engine/sim/scenario_setup.hpp"
#include "support/fixtures.hpp"

namespace nnm {
namespace {

struct Tracked {
  SimulationResult result;
  FourierReference reference;
};

Tracked track(InitialState::Kind start, const FrictionOverride& friction, double duration_s) {
  const Robot robot = load_robot(test::david_dir() / "david_arm.json");
  const Preset& preset = robot.preset("candidate 2");
  SimulationRequest request;
  request.setup.sigma_rad = preset.sigma_rad;
  request.setup.q_eq_rad = preset.q_eq_rad;
  request.initial.kind = start;
  request.initial.mode = {1, 2.0};
  request.controller.params = EspTrackingParams{};
  request.controller.target = ModeTarget{1, 2.0};
  request.friction = friction;
  request.duration_s = duration_s;
  request.sample_rate_Hz = 100.0;
  request.metric_windows = {duration_s / 2, duration_s / 2, duration_s};
  request.integrator = {1e-8, 1e-10, 0.01};  // tighter than the defaults: the exactness below is to 1e-6
  const ModesResult modes = compute_needed_modes(robot, request, modes_needed(robot, request));
  PreparedScenario scenario = prepare_scenario(robot, request, modes);
  Tracked tracked{{}, scenario.target->fourier};
  tracked.result = run_scenario(scenario, request, {});
  return tracked;
}

double max_tracking_error(const Tracked& tracked, double from_s) {
  double worst = 0.0;
  for (const SimulationFrame& f : tracked.result.frames)
    if (f.t_s >= from_s)
      worst = std::max(worst, (f.q_rad - tracked.reference.derivative(f.t_s, 0)).cwiseAbs().maxCoeff());
  return worst;
}

TEST(EspTracking, ConvergesOntoTheModeWithFriction) {
  const Tracked tracked = track(InitialState::Kind::equilibrium, {}, 6.0);
  ASSERT_EQ(tracked.result.stop_reason, SimulationStopReason::completed) << tracked.result.stop_message;
  // From 0.1 rad away at t = 0 (q_eq against q+): below 0.005 rad after 3 s (study: 0.02 with a seamed reference).
  // Measured: 1e-6 rad, the reference's own accuracy as a mode.
  EXPECT_GT(max_tracking_error(tracked, 0.0), 0.05);
  EXPECT_LT(max_tracking_error(tracked, 3.0), 0.005);
}

TEST(EspTracking, KeepsTheMotorsStillOnAnExactModeWithoutFriction) {
  const int n = 4;
  const Tracked tracked =
      track(InitialState::Kind::on_generator, {Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n)}, 3.0);
  ASSERT_EQ(tracked.result.stop_reason, SimulationStopReason::completed) << tracked.result.stop_message;
  double theta_drift = 0.0;
  for (const SimulationFrame& f : tracked.result.frames)
    theta_drift = std::max(theta_drift, (f.theta_rad - tracked.result.setup.theta_0_rad).cwiseAbs().maxCoeff());
  // The orbit is exact to the continuation's tolerance and its Fourier fit (1e-9 rad): measured 1e-8 rad.
  EXPECT_LT(theta_drift, 1e-6);
  EXPECT_LT(max_tracking_error(tracked, 0.0), 1e-6);
  EXPECT_LT(tracked.result.metrics.mechanical_power_W, 1e-4);  // nothing to do for the motors (measured 1e-6 W)
}

}  // namespace
}  // namespace nnm
