// Energy Pumping (study 4.1.2, physics.md 3.5) on candidate 2's lowest mode with the study's friction: it holds the
// mode at E_d where the same arm with its motors held at theta_0 loses most of its energy, and stays near the mode.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/sim/run_scenario.hpp"
#include "engine/sim/scenario_setup.hpp"
#include "support/fixtures.hpp"

namespace nnm {
namespace {

// The parameter: E_d [J].
class EnergyPumpingOnMode1 : public ::testing::TestWithParam<double> {};

TEST_P(EnergyPumpingOnMode1, HoldsTheModeWhereTheFreeArmDecays) {
  const double target_energy_J = GetParam();
  const Robot robot = load_robot(test::david_dir() / "david_arm.json");
  const Preset& preset = robot.preset("candidate 2");
  const ModeTarget mode{1, target_energy_J};
  SimulationRequest request;
  request.setup.sigma_rad = preset.sigma_rad;
  request.setup.q_eq_rad = preset.q_eq_rad;
  request.initial.kind = InitialState::Kind::on_generator;
  request.initial.mode = mode;
  request.controller.target = mode;
  request.duration_s = 10.0;
  request.sample_rate_Hz = 200.0;
  // Friction: the model's, the study's baseline D_m = 1, D_l = 0.1 (the request leaves it to the model).
  const ModesResult modes = compute_needed_modes(robot, request, modes_needed(robot, request));

  request.controller.params = EnergyPumpingParams{};
  PreparedScenario pumped_scenario = prepare_scenario(robot, request, modes);
  const SimulationResult pumped = run_scenario(pumped_scenario, request, {});
  ASSERT_EQ(pumped.stop_reason, SimulationStopReason::completed) << pumped.stop_message;

  SimulationRequest free_request = request;
  free_request.controller.params = FreeReleaseParams{robot.link_friction_Nms_rad(0), MotorHoldKind::pd};
  PreparedScenario free_scenario = prepare_scenario(robot, free_request, modes);
  const SimulationResult free = run_scenario(free_scenario, free_request, {});

  const double E_d = pumped.frames.front().energy_target_J;
  EXPECT_EQ(E_d, target_energy_J);  // the energy asked for, not the nearest orbit's
  // Free: the friction takes about 80 % of the energy in 10 s (measured 2.0 -> 0.39 J, 0.5 -> 0.074 J).
  EXPECT_LT(free.metrics.final_energy_J, 0.3 * E_d);
  // Pumped: the steady state (t >= 5 s) stays in a band just below E_d, inside the study's 0.15 J band of oscillating
  // error. Measured with the default eps and v_s: mean -0.026 J, band -0.037 .. -0.019 J at 0.5 J; mean -0.065 J,
  // band -0.129 .. -0.029 J at 2 J (the former fixed v_s = 0.2 rad^2/s and eps = 0.1 left -0.17 J at 0.5 J).
  const SimulationMetrics& m = pumped.metrics;
  EXPECT_LT(std::abs(m.energy_error_ss_mean_J), 0.1);
  EXPECT_GT(m.energy_error_ss_min_J, -0.15);
  EXPECT_LT(m.energy_error_ss_max_J, 0.15);
  // And on the mode: RMS distance to the orbit below 0.02 rad (measured 0.001-0.004 rad; the study's EP: 0.18 rad).
  EXPECT_LT(m.distance_to_mode_rad, 0.02);
  EXPECT_GT(m.palm_samples, 8);
  EXPECT_GT(m.mechanical_power_W, 0.0);
}

// A low and a high energy: the default eps and v_s (the target orbit's peak modal velocity) scale with the energy.
INSTANTIATE_TEST_SUITE_P(Candidate2, EnergyPumpingOnMode1, ::testing::Values(0.5, 2.0),
                         [](const auto& info) { return info.index == 0 ? "half_joule" : "two_joules"; });

}  // namespace
}  // namespace nnm
