// Study 3.3 on the David-like arm (candidate 2): released at rest on a generator with link-side damping d, the arm
// slides along that generator: d = +0.1 decays to the equilibrium, d = -0.1 grows, and the rest points stay near the
// computed generator curve.
//
// Which mode: D_l = d I damps mode k at the rate d v_k^T v_k / 2 (M0-normalized shapes): about 0.07 /s for candidate
// 2's lowest mode (shoulder-driven, 2.4 Hz) and 0.72 /s for its highest (upper-arm rotation, 6.8 Hz). Decay therefore
// settles onto the lowest mode's generator, and growth onto the highest one's; on any other generator the faster
// modes that rounding excites outgrow the released one (on the lowest, after about 12 s).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "engine/metrics/distance_to_mode.hpp"
#include "engine/sim/run_scenario.hpp"
#include "engine/sim/scenario_setup.hpp"
#include "support/fixtures.hpp"

namespace nnm {
namespace {

struct Candidate2 {
  Robot robot = load_robot(test::david_dir() / "david_arm.json");
  SimulationRequest base;

  Candidate2() {
    const Preset& preset = robot.preset("candidate 2");
    base.setup.sigma_rad = preset.sigma_rad;
    base.setup.q_eq_rad = preset.q_eq_rad;
    base.initial.kind = InitialState::Kind::on_generator;
  }

  // The whole generator of mode k as one curve: q- points (far to near), q_eq, q+ points (near to far).
  Eigen::MatrixXd generator_curve(int mode, double* reach_J) {
    SimulationRequest request = base;
    request.initial.mode = {mode, 20.0};  // beyond the end: continuation stops at a deflection bound
    const ModesResult modes = compute_needed_modes(robot, request, modes_needed(robot, request));
    const std::vector<GeneratorPoint>& points = modes.generators.front().points;
    *reach_J = points.back().energy_J;
    const int count = static_cast<int>(points.size());
    Eigen::MatrixXd curve(4, 2 * count + 1);
    for (int j = 0; j < count; ++j) {
      curve.col(count - 1 - j) = points[j].q_minus_rad;
      curve.col(count + 1 + j) = points[j].q_plus_rad;
    }
    curve.col(count) = modes.equilibrium.q_rad;
    return curve;
  }

  SimulationResult release(int mode, double energy_J, double d_Nms_rad, double duration_s) {
    SimulationRequest request = base;
    request.initial.mode = {mode, energy_J};
    request.controller.params = FreeReleaseParams{d_Nms_rad, MotorHoldKind::locked};
    request.duration_s = duration_s;
    request.sample_rate_Hz = 100.0;
    const ModesResult modes = compute_needed_modes(robot, request, modes_needed(robot, request));
    PreparedScenario scenario = prepare_scenario(robot, request, modes);
    return run_scenario(scenario, request, {});
  }
};

// Largest distance of the rest points (either side) from the curve, and their number.
std::pair<double, int> rest_point_distance(const SimulationResult& result, const Eigen::MatrixXd& curve) {
  double worst = 0.0;
  int count = 0;
  for (const PalmMark& mark : result.palm_marks) {
    if (mark.kind == PalmMark::Kind::plate_crossing) continue;
    worst = std::max(worst, distance_to_polyline(mark.q_rad, curve, false));
    ++count;
  }
  return {worst, count};
}

TEST(FreeRelease, PositiveLinkDampingDecaysToTheEquilibriumAlongTheGenerator) {
  Candidate2 arm;
  double reach_J = 0.0;
  const Eigen::MatrixXd curve = arm.generator_curve(1, &reach_J);
  // The study started at 20 J, "towards the end of the generator"; this generator ends at a deflection bound near 9 J.
  const double start_J = 8.5;
  ASSERT_GT(reach_J, start_J);
  const SimulationResult result = arm.release(1, start_J, 0.1, 30.0);
  ASSERT_EQ(result.stop_reason, SimulationStopReason::completed) << result.stop_message;
  const double initial_J = result.frames.front().energy_J;
  EXPECT_NEAR(initial_J, start_J, 0.01 * start_J);  // continuation lands on its energy limit
  // E decays about as exp(-0.15 t) and never rises: below 2 % after 30 s.
  EXPECT_LT(result.metrics.final_energy_J, 0.02 * initial_J);
  for (std::size_t k = 1; k < result.frames.size(); ++k)
    ASSERT_LE(result.frames[k].energy_J, result.frames[k - 1].energy_J + 1e-9) << "t " << result.frames[k].t_s;
  const auto [distance, rest_points] = rest_point_distance(result, curve);
  EXPECT_GT(rest_points, 130);  // about 2 per period of 0.35 .. 0.42 s
  // The rest points span 0.3 rad of joint space along the generator and stay within 0.015 rad of it (measured
  // 0.007 rad, at the start, where damping bends the high-energy orbit most).
  EXPECT_LT(distance, 0.015);
  RecordProperty("max_rest_point_distance_rad", std::to_string(distance));
}

TEST(FreeRelease, NegativeLinkDampingGrowsAlongTheGeneratorToItsEnd) {
  Candidate2 arm;
  double reach_J = 0.0;
  const Eigen::MatrixXd curve = arm.generator_curve(4, &reach_J);
  const SimulationResult result = arm.release(4, 0.06, -0.1, 10.0);
  // E grows about as exp(1.4 t) and never falls, until the generator ends at a deflection bound: a hard stop there.
  ASSERT_EQ(result.stop_reason, SimulationStopReason::deflection_bound) << result.stop_message;
  EXPECT_LT(result.end_time_s, 5.0);
  for (std::size_t k = 1; k < result.frames.size(); ++k)
    ASSERT_GE(result.frames[k].energy_J, result.frames[k - 1].energy_J - 1e-9) << "t " << result.frames[k].t_s;
  // It stops where the generator ends (the reach is the orbit whose deflection touches the bound): within 10 %.
  EXPECT_NEAR(result.metrics.final_energy_J, reach_J, 0.1 * reach_J);
  const auto [distance, rest_points] = rest_point_distance(result, curve);
  EXPECT_GT(rest_points, 30);
  EXPECT_LT(distance, 0.001);  // measured 7.5e-5 rad
  RecordProperty("max_rest_point_distance_rad", std::to_string(distance));
}

}  // namespace
}  // namespace nnm
