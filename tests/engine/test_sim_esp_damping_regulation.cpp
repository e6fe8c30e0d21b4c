// ESP with energy-regulating damping (the study's 5.2, issue 14): ESP regulation at the equilibrium whose link damping
// D = K_E tanh(2 (E - E_d)) brings the energy to E_d from below and from above, with the energy balance of every
// controller. Candidate 1's elbow-driven mode (6 Hz) with the study's friction, which ESP compensates.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "engine/sim/run_scenario.hpp"
#include "engine/sim/scenario_setup.hpp"
#include "support/david_arm.hpp"

namespace nnm {
namespace {

struct Start {
  double initial_J;
  double target_J;
};

class EspDampingRegulationRun : public ::testing::TestWithParam<Start> {};

TEST_P(EspDampingRegulationRun, EnergyReachesTheTargetBand) {
  const Start start = GetParam();
  const Robot& robot = test::david_arm();
  const Preset& preset = robot.preset("candidate 1");
  SimulationRequest request;
  request.setup.sigma_rad = preset.sigma_rad;
  request.setup.q_eq_rad = preset.q_eq_rad;
  request.initial.kind = InitialState::Kind::on_generator;
  request.initial.mode = {3, start.initial_J};
  const EspDampingRegulationParams params;
  request.controller.params = params;
  request.controller.target = ModeTarget{3, start.target_J};
  request.duration_s = 6.0;
  request.sample_rate_Hz = 500.0;
  request.metric_windows = {3.0, 3.0, 6.0};
  const ModesResult modes = compute_needed_modes(robot, request, modes_needed(robot, request));
  PreparedScenario scenario = prepare_scenario(robot, request, modes);
  const SimulationResult result = run_scenario(scenario, request, {});
  ASSERT_EQ(result.stop_reason, SimulationStopReason::completed) << result.stop_message;
  // The frames' d is the law's D, so that E - E_d = atanh(D / K_E) / 2 at every frame: the law acts as written.
  for (const SimulationFrame& f : result.frames) {
    ASSERT_LE(std::abs(f.link_damping_Nms_rad), params.gain_K_E_Nms_rad);
    ASSERT_NEAR(std::tanh(2.0 * (f.energy_J - start.target_J)) * params.gain_K_E_Nms_rad, f.link_damping_Nms_rad,
                1e-6 * params.gain_K_E_Nms_rad);
  }
  // From an error of 0.4 J to the band: the steady D balances ESP's own losses (D_theta on eta~'), so that E settles
  // at E_d + atanh(D / K_E) / 2, and within a period the motors move the springs' energy by a few 0.01 J (measured:
  // mean -0.008 J, RMS 0.026 J, extremes +-0.05 J, from both sides). The bound is the study's EP band, 0.15 J: the
  // hybrid must regulate at least as well as the controller it is to replace.
  const double initial_error_J = std::abs(start.initial_J - start.target_J);
  EXPECT_LT(std::abs(result.metrics.energy_error_ss_mean_J), 0.15);
  EXPECT_LT(result.metrics.energy_error_ss_rms_J, 0.15);
  EXPECT_LT(result.metrics.energy_error_ss_rms_J, 0.5 * initial_error_J);
  // The energy balance at the default tolerances (README: about 2e-5 J over 10 s).
  EXPECT_LT(result.metrics.energy_balance_error_J, 1e-4);
  std::ostringstream record;
  record << "E - E_d after 3 s: mean " << result.metrics.energy_error_ss_mean_J << " J, rms "
         << result.metrics.energy_error_ss_rms_J << " J, distance to mode " << result.metrics.distance_to_mode_rad
         << " rad, power " << result.metrics.mechanical_power_W << " W, balance "
         << result.metrics.energy_balance_error_J << " J";
  RecordProperty("steady_state", record.str());
}

INSTANTIATE_TEST_SUITE_P(FromBelowAndAbove, EspDampingRegulationRun,
                         ::testing::Values(Start{0.6, 1.0}, Start{1.4, 1.0}),
                         [](const ::testing::TestParamInfo<Start>& info) {
                           return info.param.initial_J < info.param.target_J ? "from_below" : "from_above";
                         });

}  // namespace
}  // namespace nnm
