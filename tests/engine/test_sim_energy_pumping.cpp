// Energy Pumping (study 4.1.2, physics.md 3.5) on candidate 2's lowest mode with the study's friction: it holds the
// mode at E_d where the same arm with its motors held at theta_0 loses most of its energy, and stays near the mode.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/control/energy_pumping.hpp"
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

// The law's input, built joint by joint from the static torque at theta_0 and its change per unit scale, against the
// composition it replaces: theta_d = theta_0 + Dq scale, then MotorPd::input with StaticTorque::at(theta_d).
TEST(EnergyPumpingInput, IsTheMotorPdAtThePumpedSetPointWithItsStaticTorque) {
  const int n = 3;
  StaticTorque static_torque;
  static_torque.theta_ref_rad = Eigen::Vector3d(0.1, -0.4, 0.7);
  static_torque.tau_ref_Nm = Eigen::Vector3d(2.0, -5.0, 0.3);
  static_torque.dtau_dtheta_Nm_rad = Eigen::Matrix3d{{40.0, -3.0, 1.0}, {-3.0, 25.0, 2.0}, {1.0, 2.0, 9.0}};
  const MotorPd pd{Eigen::Vector3d(300.0, 200.0, 80.0), Eigen::Vector3d(5.0, 4.0, 1.5)};
  const Eigen::Vector3d dq_rad(0.3, -0.2, 0.5), theta_0_rad(0.12, -0.35, 0.66);
  const double eps = 0.05, velocity_scale_rad2_s = 0.4, target_energy_J = 2.0;
  const EnergyPumping law(eps, velocity_scale_rad2_s, target_energy_J, dq_rad, theta_0_rad, static_torque, pd);
  ControlContext<double> c(n);
  c.q = Eigen::Vector3d(0.2, -0.3, 0.6);
  c.qd = Eigen::Vector3d(0.8, -0.1, 0.4);
  c.theta = Eigen::Vector3d(0.15, -0.33, 0.61);
  c.thetad = Eigen::Vector3d(0.5, 0.2, -0.3);
  c.energy_J = 1.3;
  const double scale = -eps * std::tanh(2.0 * (c.energy_J - target_energy_J)) *
                       std::tanh(dq_rad.dot(c.qd) / velocity_scale_rad2_s);
  const Eigen::VectorXd theta_d = theta_0_rad + dq_rad * scale;
  const Eigen::VectorXd expected = pd.input<double>(c, theta_d, static_torque.at<double>(theta_d));
  // The same sums in another order: a few roundings of the largest term (about 10 N m).
  EXPECT_LT((law.motor_input<double>(c) - expected).lpNorm<Eigen::Infinity>(), 1e-13);
}

}  // namespace
}  // namespace nnm
