// Issue 9, finding 1: runs that could not be stopped. Cancellation holds inside one integrator call (CVODE and the
// modes shooter's CVODES), every integrator call ends, and meaningless scenario numbers are refused up front.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>

#include "engine/common/errors.hpp"
#include "engine/modes/brake_orbit_shooter.hpp"
#include "engine/modes/equilibrium.hpp"
#include "engine/modes/locked_motor_arm.hpp"
#include "engine/sim/request_checks.hpp"
#include "engine/sim/run_scenario.hpp"
#include "engine/sim/scenario_setup.hpp"
#include "engine/sundials/context.hpp"
#include "engine/sundials/cvode.hpp"
#include "support/david_arm.hpp"

namespace nnm {
namespace {

using test::david_arm;

// The scenario past the request checks: a plate at z = 1e300 m pushes the palm with ~1e304 N from t = 0.
PreparedScenario plate_out_of_reach(const SimulationRequest& request) {
  PreparedScenario scenario = prepare_scenario(david_arm(), request, ModesResult{});
  scenario.plant.plate = ImpactParams{1e300, 6000.0, 2000.0};
  return scenario;
}

std::string failing_field(const SimulationRequest& request) {
  try {
    check_simulation_request(david_arm(), request);
  } catch (const InputError& e) {
    return e.field();
  }
  return "";
}

TEST(Hardening, AnInterruptEndsTheRunningCvodeCallAtTheNextCallback) {
  SundialsContext context;
  long evaluations = 0;
  const long interrupt_after = 50;
  Cvode cvode(
      context.get(), 1,
      [&](double, Cvode::ConstVectorRef y, Cvode::VectorRef ydot) {
        ++evaluations;
        ydot = -y;
      },
      CvodeOptions{});
  cvode.set_interrupt([&] { return evaluations >= interrupt_after; });
  cvode.reset(0.0, Eigen::VectorXd::Ones(1));
  // y' = -y to t = 1e4 takes thousands of evaluations in this one call: it ends at the 50th.
  EXPECT_THROW(cvode.advance_to(1e4), IntegrationInterrupted);
  EXPECT_EQ(evaluations, interrupt_after);
  EXPECT_LT(cvode.time(), 1e4);
}

TEST(Hardening, EveryCallEndsWithinItsEvaluationBudget) {
  SundialsContext context;
  CvodeOptions options;
  options.max_evaluations_per_step = 3;  // fewer than CVODES' first step needs (its initial step estimate alone)
  long evaluations = 0;
  Cvode cvode(
      context.get(), 1,
      [&](double, Cvode::ConstVectorRef y, Cvode::VectorRef ydot) {
        ++evaluations;
        ydot = -y;
      },
      options);
  cvode.reset(0.0, Eigen::VectorXd::Ones(1));
  std::string failure;
  try {
    cvode.step_towards(1.0);
  } catch (const IntegrationError& e) {
    failure = e.what();
  }
  EXPECT_NE(failure.find("no progress: 3 callback evaluations"), std::string::npos) << failure;
  EXPECT_EQ(evaluations, 3);
}

TEST(Hardening, CancellingARunStopsItInsideTheFirstIntegratorCall) {
  const SimulationRequest request = test::candidate_1_pd_hold(1.0);
  PreparedScenario scenario = prepare_scenario(david_arm(), request, ModesResult{});
  SimulationCallbacks callbacks;
  callbacks.cancelled = [] { return true; };
  const SimulationResult result = run_scenario(scenario, request, callbacks);
  EXPECT_EQ(result.stop_reason, SimulationStopReason::cancelled) << result.stop_message;
  EXPECT_EQ(result.solver.steps, 0);  // polled between steps only, the first step would have been completed
}

TEST(Hardening, AnExplodingRunEndsAsAnIntegratorFailure) {
  const SimulationRequest request = test::candidate_1_pd_hold(1.0);
  PreparedScenario scenario = plate_out_of_reach(request);
  const SimulationResult result = run_scenario(scenario, request, {});
  EXPECT_EQ(result.stop_reason, SimulationStopReason::integrator_failure) << result.stop_message;
  EXPECT_NE(result.stop_message.find("step size fell below rounding"), std::string::npos) << result.stop_message;
  EXPECT_LT(result.end_time_s, 1.0);
}

TEST(Hardening, ACancelledModesShotStopsInsideItsIntegration) {
  const Preset& preset = david_arm().preset("candidate 1");
  auto arm = std::make_shared<const ElasticArm>(make_elastic_arm(david_arm(), preset.sigma_rad));
  const Equilibrium eq = equilibrium_from_link(*arm, preset.q_eq_rad);
  LockedMotorArm system(arm, eq.theta_rad);
  std::atomic<bool> cancel{false};
  BrakeOrbitShooter shooter(system, eq.q_rad, 1e-10, &cancel);
  const Eigen::VectorXd q0 = eq.q_rad + Eigen::VectorXd::Constant(eq.q_rad.size(), 0.01);
  EXPECT_NO_THROW(shooter.shoot(q0, 0.05, 4, ShotSensitivities::full));
  cancel = true;
  EXPECT_THROW(shooter.shoot(q0, 0.05, 4, ShotSensitivities::full), IntegrationInterrupted);
}

TEST(Hardening, MeaninglessScenarioNumbersAreRefusedNamingTheField) {
  EXPECT_EQ(failing_field(test::candidate_1_pd_hold(1.0)), "");
  SimulationRequest r = test::candidate_1_pd_hold(1.0);
  r.impacts = ImpactParams{1e300, 6000.0, 2000.0};
  EXPECT_EQ(failing_field(r), "impacts.z");
  r.impacts = ImpactParams{-2.0, 6000.0, 2000.0};  // the palm stays within about 0.9 m of the base
  EXPECT_EQ(failing_field(r), "impacts.z");
  r.impacts = ImpactParams{-0.5, 1e300, 2000.0};
  EXPECT_EQ(failing_field(r), "impacts.K");
  r.impacts = ImpactParams{-0.5, 6000.0, std::nan("")};
  EXPECT_EQ(failing_field(r), "impacts.d");
  r.impacts = ImpactParams{-0.5, 6000.0, 2000.0};
  EXPECT_EQ(failing_field(r), "");
  r = test::candidate_1_pd_hold(1e300);
  EXPECT_EQ(failing_field(r), "duration");
  r = test::candidate_1_pd_hold(1.0);
  r.sample_rate_Hz = 1e300;
  EXPECT_EQ(failing_field(r), "sample_rate");
  r = test::candidate_1_pd_hold(1.0);
  r.integrator.relative_tolerance = 1e-300;
  EXPECT_EQ(failing_field(r), "integrator.rtol");
  r = test::candidate_1_pd_hold(1.0);
  r.integrator.absolute_tolerance = 10.0;
  EXPECT_EQ(failing_field(r), "integrator.atol");
  r = test::candidate_1_pd_hold(1.0);
  r.integrator.max_step_s = 1e-300;
  EXPECT_EQ(failing_field(r), "integrator.max_step");
  r = test::candidate_1_pd_hold(1.0);
  r.friction.link_Nms_rad = Eigen::VectorXd::Constant(4, 1e300);
  EXPECT_EQ(failing_field(r), "friction.link");
  r = test::candidate_1_pd_hold(1.0);
  r.controller.motor_kp_Nm_rad.assign(4, 1e300);
  EXPECT_EQ(failing_field(r), "controller.kp");
  r = test::candidate_1_pd_hold(1.0);
  r.controller.params = FreeReleaseParams{-1e300, MotorHoldKind::locked};
  EXPECT_EQ(failing_field(r), "controller.d");
  r = test::candidate_1_pd_hold(1.0);
  r.initial.kind = InitialState::Kind::on_generator;
  r.initial.mode = {5, 1.0};  // 4 joints, 4 modes
  EXPECT_EQ(failing_field(r), "initial.on_generator");
  r = test::candidate_1_pd_hold(1.0);
  (*r.setup.q_eq_rad)(0) = 3.0;  // shoulder_1's upper limit is 2.37 rad
  EXPECT_EQ(failing_field(r), "q_eq_deg");
}

}  // namespace
}  // namespace nnm
