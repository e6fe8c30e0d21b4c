// The energy balance of physics.md (1)-(3) for every controller: E(t) - E(0) equals the supplied energy, the integral
// of psi^T theta' - q'^T D_l q' + q'^T tau_ext integrated alongside, to integration accuracy. The supplied power is
// written from the physics (spring torque, friction or the controller's link damping, contact force) while E comes from
// the state, so a sign error in any law that enters the dynamics, in ABA's torque or in (3) breaks it by the energy
// that flowed (of order 1 J here).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>

#include "engine/sim/run_scenario.hpp"
#include "engine/sim/scenario_setup.hpp"
#include "support/david_arm.hpp"

namespace nnm {
namespace {

struct Case {
  Case(std::string name_, ControllerParams params_, double target_J_,
       std::optional<StartupParams> startup_ = std::nullopt, bool impacts_ = false)
      : name(std::move(name_)), params(std::move(params_)), target_J(target_J_), startup(std::move(startup_)),
        impacts(impacts_) {}
  std::string name;
  ControllerParams params;
  double target_J;                        // the controller's target orbit on the same mode; 0: none
  std::optional<StartupParams> startup;   // else it starts at rest on the mode
  bool impacts;
};

StartupParams short_startup() {
  StartupParams startup;
  startup.ramp_time_s = 0.5;
  startup.switch_time_s = 0.8;
  return startup;
}

void PrintTo(const Case& c, std::ostream* out) { *out << c.name; }

class EnergyBalance : public ::testing::TestWithParam<Case> {};

TEST_P(EnergyBalance, SuppliedEnergyMatchesTheChangeOfE) {
  const Case& c = GetParam();
  const Robot& robot = test::david_arm();
  const Preset& preset = robot.preset("candidate 1");
  SimulationRequest request;
  request.setup.sigma_rad = preset.sigma_rad;
  request.setup.q_eq_rad = preset.q_eq_rad;
  const ModeTarget mode{3, 1.0};  // candidate 1's elbow-driven mode (6 Hz), released at 1 J
  request.startup = c.startup;
  if (!c.startup) {
    request.initial.kind = InitialState::Kind::on_generator;
    request.initial.mode = mode;
  }
  request.controller.params = c.params;
  if (c.target_J > 0.0) request.controller.target = ModeTarget{mode.generator, c.target_J};
  if (c.impacts) request.impacts = ImpactParams{-0.5, 6000.0, 2000.0};  // 1 cm above the palm's low point, -0.510 m
  request.duration_s = 2.0;
  request.sample_rate_Hz = 500.0;
  request.integrator = {1e-8, 1e-10, 0.01};  // tighter than the defaults, so that a 1e-4 J bound means something
  const ModesResult modes = compute_needed_modes(robot, request, modes_needed(robot, request));
  PreparedScenario scenario = prepare_scenario(robot, request, modes);
  const SimulationResult result = run_scenario(scenario, request, {});
  ASSERT_EQ(result.stop_reason, SimulationStopReason::completed) << result.stop_message;
  double flowed = 0.0;  // the largest energy that has flowed in or out
  for (const SimulationFrame& f : result.frames) flowed = std::max(flowed, std::abs(f.supplied_energy_J));
  // CVODE at rtol 1e-8, atol 1e-10 over about 10^4 steps: measured 2e-7 .. 2e-5 J (the largest with the link damping
  // d(E) of controller 2).
  EXPECT_LT(result.metrics.energy_balance_error_J, 1e-4) << "energy flowed up to " << flowed << " J";
  std::ostringstream record;
  record << result.metrics.energy_balance_error_J << " J of " << flowed << " J";
  RecordProperty("balance_error", record.str());
}

INSTANTIATE_TEST_SUITE_P(
    EveryController, EnergyBalance,
    ::testing::Values(Case("free_locked", FreeReleaseParams{0.3, MotorHoldKind::locked}, 0.0),
                      Case("free_negative_pd", FreeReleaseParams{-0.05, MotorHoldKind::pd}, 0.0),
                      Case("link_damping_regulation", LinkDampingRegulationParams{0.2, MotorHoldKind::locked}, 1.3),
                      Case("pd_hold", PdHoldParams{}, 0.0),
                      Case("startup_then_regulation", LinkDampingRegulationParams{0.2, MotorHoldKind::pd}, 1.0,
                           short_startup()),
                      Case("energy_pumping", EnergyPumpingParams{}, 1.3), Case("esp_tracking", EspTrackingParams{}, 1.0),
                      Case("esp_tracking_seamed", EspTrackingParams{{}, EspReferenceKind::seamed, 1e-3}, 1.0),
                      Case("non_modal", NonModalParams{}, 1.0),
                      Case("esp_damping_regulation", EspDampingRegulationParams{}, 1.3),
                      Case("energy_pumping_impacts", EnergyPumpingParams{}, 1.0, std::nullopt, true),
                      // the motor offset jumps at every hit (near (0.15, -0.017) m here): the balance holds across them
                      Case("energy_pumping_strike_learning",
                           EnergyPumpingParams{std::nullopt, std::nullopt,
                                               StrikeLearningParams{Eigen::Vector3d(0.155, -0.012, -0.5), 0.15}},
                           1.0, std::nullopt, true)),
    [](const ::testing::TestParamInfo<Case>& info) { return info.param.name; });

}  // namespace
}  // namespace nnm
