// Issue 9, finding 1: runs that could not be stopped. Cancellation holds inside one integrator call (CVODE and the
// modes shooter's CVODES), every integrator call ends, and meaningless scenario numbers are refused up front.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <optional>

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

// The InputError check_simulation_request throws, if any.
std::optional<InputError> check_failure(const SimulationRequest& request) {
  try {
    check_simulation_request(david_arm(), request);
  } catch (const InputError& e) {
    return e;
  }
  return std::nullopt;
}

std::string failing_field(const SimulationRequest& request) {
  const std::optional<InputError> failure = check_failure(request);
  return failure ? failure->field() : "";
}

std::string failing_reason(const SimulationRequest& request) {
  const std::optional<InputError> failure = check_failure(request);
  return failure ? failure->reason() : "";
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

// Issue f-sim 1-3: the work a run may ask for is bounded. Frames: about 3 KB of peak memory each (the frames, their
// JSON and its text), so the 5e5 at the cap take 1.5 GB (README). Palm marks follow from the duration bound: the run made 342 347 in 30 000 s,
// so 1e4 s holds about 1.1e5 (1.2 KB each, 140 MB).
TEST(Hardening, DurationFramesAndStepsAreBoundedNamingTheField) {
  using B = ScenarioBounds;
  SimulationRequest r = test::candidate_1_pd_hold(B::max_duration_s);
  r.sample_rate_Hz = B::min_sample_rate_Hz;
  EXPECT_EQ(failing_field(r), "");  // 1e4 s at the default max_step 0.01: 1e6 steps
  r.duration_s = 1.0001 * B::max_duration_s;
  EXPECT_EQ(failing_field(r), "duration");
  r.duration_s = 1e6;  // the run of days: 1e12 steps at max_step 1e-6
  r.integrator.max_step_s = 1e-6;
  EXPECT_EQ(failing_field(r), "duration");
  r.duration_s = B::max_steps * 1e-6;  // exactly the step budget
  EXPECT_EQ(failing_field(r), "");
  r.duration_s *= 1.01;
  EXPECT_EQ(failing_field(r), "integrator.max_step");
  EXPECT_NE(failing_reason(r).find("1e+07"), std::string::npos) << failing_reason(r);

  r = test::candidate_1_pd_hold(5.0);
  r.sample_rate_Hz = B::max_sample_rate_Hz;  // exactly the frame cap
  EXPECT_EQ(failing_field(r), "");
  r.duration_s = 5.1;
  EXPECT_EQ(failing_field(r), "sample_rate");
  EXPECT_NE(failing_reason(r).find("500000"), std::string::npos) << failing_reason(r);
}

// Issue f-sim 7: what needs no computation is refused before a job: a controller without its target, a start-up
// switching before its ramp ends, a start-up to no orbit.
TEST(Hardening, MissingTargetsAndAStartupBeforeItsRampAreRefusedUpFront) {
  SimulationRequest r = test::candidate_1_pd_hold(1.0);
  for (const ControllerParams& params : {ControllerParams(EnergyPumpingParams{}), ControllerParams(EspTrackingParams{}),
                                         ControllerParams(NonModalParams{}), ControllerParams(LinkDampingRegulationParams{}),
                                         ControllerParams(EspDampingRegulationParams{})}) {
    r.controller.params = params;
    EXPECT_EQ(failing_field(r), "controller.target") << controller_type_name(params);
    EXPECT_EQ(failing_reason(r).rfind("missing", 0), 0u) << failing_reason(r);  // the API's 400 missing_field
  }
  r.controller.target = ModeTarget{1, 0.5};
  EXPECT_EQ(failing_field(r), "");
  r.startup = StartupParams{};
  r.startup->ramp_time_s = 3.0;
  r.startup->switch_time_s = 1.0;
  EXPECT_EQ(failing_field(r), "startup.switch_time");
  r.startup->switch_time_s = 3.0;
  EXPECT_EQ(failing_field(r), "");
  r.controller = ControllerSpec{};
  r.controller.params = FreeReleaseParams{};
  EXPECT_EQ(failing_field(r), "startup.target");
}

// Issue f-sim 6: a normal's length neither overflows nor underflows: each is the unit normal of its direction.
TEST(Hardening, HugeAndTinyPlateNormalsAreTheirDirection) {
  SimulationRequest r = test::candidate_1_pd_hold(1.0);
  ImpactParams plate;
  plate.oriented = true;
  plate.plane.point_W = Eigen::Vector3d(0.0, 0.0, -0.6);
  for (const Eigen::Vector3d& normal : {Eigen::Vector3d(0.0, 0.0, 1e160), Eigen::Vector3d(0.0, 0.0, 1e-300)}) {
    plate.plane.normal_W = normal;
    r.impacts = plate;
    EXPECT_EQ(failing_field(r), "");
    EXPECT_EQ(plate_plane(plate).normal_W, Eigen::Vector3d::UnitZ());  // exact: one non-zero component
  }
  plate.plane.normal_W = Eigen::Vector3d(-1e308, -1e308, 0.0);
  // Each component -1/sqrt(2) to the rounding of one division and one square root (a few ulp).
  EXPECT_NEAR(plate_plane(plate).normal_W.x(), -std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(plate_plane(plate).normal_W.y(), -std::sqrt(0.5), 1e-15);
  plate.plane.normal_W = Eigen::Vector3d::Zero();
  r.impacts = plate;
  EXPECT_EQ(failing_field(r), "impacts.normal");
}

// The InputError prepare_scenario throws, if any (a request that needs no modes).
std::optional<InputError> prepare_failure(const SimulationRequest& request) {
  try {
    prepare_scenario(david_arm(), request, ModesResult{});
  } catch (const InputError& e) {
    return e;
  }
  return std::nullopt;
}

// Issue f-sim 5: a plate the palm starts inside is refused before the run, naming the plate's field and the depth.
TEST(Hardening, APlateThePalmStartsInsideIsRefused) {
  SimulationRequest r = test::candidate_1_pd_hold(1.0);
  r.impacts = ImpactParams{0.5, 6000.0, 2000.0};  // within reach, above the hanging palm
  std::optional<InputError> failure = prepare_failure(r);
  ASSERT_TRUE(failure.has_value());
  EXPECT_EQ(failure->field(), "impacts.z");
  EXPECT_NE(failure->reason().find("m inside the plate"), std::string::npos) << failure->reason();
  ImpactParams oriented;
  oriented.oriented = true;
  oriented.plane = {Eigen::Vector3d(0.0, 0.0, 0.5), Eigen::Vector3d::UnitZ()};
  r.impacts = oriented;
  failure = prepare_failure(r);
  ASSERT_TRUE(failure.has_value());
  EXPECT_EQ(failure->field(), "impacts.point");
  r.impacts = ImpactParams{-0.6, 6000.0, 2000.0};  // below the palm: prepared
  EXPECT_FALSE(prepare_failure(r).has_value());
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
