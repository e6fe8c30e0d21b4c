// Iterative learning of the strike point (engine/control/strike_learning.hpp): the learning law against its closed
// form on a linear plant (hit by hit and over a window of hits), its plate axes, its input checks, and its convergence
// on the David-like arm with impacts against a run without learning.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/common/errors.hpp"
#include "engine/sim/request_checks.hpp"
#include "engine/sim/run_scenario.hpp"
#include "engine/sim/scenario_setup.hpp"
#include "engine/sim/strike_setup.hpp"
#include "support/david_arm.hpp"

namespace nnm {
namespace {

constexpr double kEnergy_J = 0.3;

SimulationRequest strike_request(double plate_z_m, const std::optional<StrikeLearningParams>& strike) {
  const Preset& preset = test::david_arm().preset("candidate 1");
  SimulationRequest request;
  request.setup.sigma_rad = preset.sigma_rad;
  request.setup.q_eq_rad = preset.q_eq_rad;
  request.initial.kind = InitialState::Kind::on_generator;
  request.initial.mode = {3, kEnergy_J};
  EnergyPumpingParams pumping;
  pumping.strike = strike;
  request.controller.params = pumping;
  request.controller.target = ModeTarget{3, kEnergy_J};
  request.impacts = ImpactParams{plate_z_m, 6000.0, 2000.0};
  request.duration_s = 4.0;
  request.sample_rate_Hz = 200.0;
  return request;
}

// On a linear plant, p_hit = p_0 + S_W Dtheta with the plate's axes A and S = A^T S_W known to the learning, each hit
// leaves e_{k+1} = e_k - gain S S^+ e_k = (1 - gain) e_k (S S^+ = I for S of rank 2): exactly geometric. This is the
// law's closed form (the arm's behaviour: ConvergesOnTheArmWithImpacts below).
TEST(StrikeLearning, MissShrinksGeometricallyOnALinearPlant) {
  const Eigen::Vector3d normal(0.2, -0.1, 1.0);
  const Eigen::Matrix<double, 3, 2> axes = plate_axes(normal);
  Eigen::MatrixXd s_W(3, 4);  // a palm shift per motor, in the plate (the learning sees its tangent part)
  s_W << 0.30, -0.10, 0.05, 0.02, 0.04, 0.25, -0.08, 0.01, 0.0, 0.0, 0.0, 0.0;
  s_W.row(2) = -(normal.x() * s_W.row(0) + normal.y() * s_W.row(1)) / normal.z();  // tangent to the plate
  const Eigen::Vector3d p_0(0.15, -0.02, -0.5);
  const Eigen::Vector3d target = p_0 + axes * Eigen::Vector2d(0.008, -0.005);
  for (const double gain : {0.3, 0.5, 1.0}) {
    StrikeLearning learning(target, axes, axes.transpose() * s_W, gain);
    double previous = NAN;
    for (int k = 0; k < 12; ++k) {
      learning.record_hit(0.1 * k, p_0 + s_W * learning.offset_rad());
      const double miss = learning.cycles().back().miss_m.norm();
      if (k == 0) EXPECT_NEAR(miss, std::hypot(0.008, 0.005), 1e-15);
      // Rounding in S^+ (condition about 3) and the sums: 1e-12 of the miss.
      else EXPECT_NEAR(miss, (1.0 - gain) * previous, 1e-12 + 1e-9 * previous) << "gain " << gain << ", hit " << k;
      previous = miss;
    }
  }
  // gain 0 only records: the offset stays zero.
  StrikeLearning recorder(target, axes, axes.transpose() * s_W, 0.0);
  EXPECT_FALSE(recorder.record_hit(0.0, p_0));
  EXPECT_EQ(recorder.offset_rad().norm(), 0.0);
}

// Over a window of m hits the same plant follows e_{k+1} = e_k - (gain / m) (e_k + .. + e_{k-m+1}) once m hits are in
// (the mean of those there are before): the recursion computed here beside the learning.
TEST(StrikeLearning, WindowedMissFollowsItsRecursionOnALinearPlant) {
  const Eigen::Matrix<double, 3, 2> axes = plate_axes(Eigen::Vector3d::UnitZ());
  Eigen::MatrixXd s_W = Eigen::MatrixXd::Zero(3, 2);
  s_W << 0.3, -0.1, 0.05, 0.25, 0.0, 0.0;
  const Eigen::Vector3d p_0(0.15, -0.02, -0.5), target = p_0 + Eigen::Vector3d(0.004, 0.003, 0.0);
  constexpr double kGain = 0.3;
  constexpr int kWindow = 3;
  StrikeLearning learning(target, axes, axes.transpose() * s_W, kGain, kWindow);
  std::vector<Eigen::Vector2d> expected{Eigen::Vector2d(0.004, 0.003)};
  for (int k = 0; k < 15; ++k) {
    learning.record_hit(0.1 * k, p_0 + s_W * learning.offset_rad());
    const Eigen::Vector2d& miss = learning.cycles().back().miss_m;
    // Rounding in S^+ (condition about 1.6) and the sums: 1e-12 of the 5 mm miss.
    EXPECT_LT((miss - expected.back()).norm(), 1e-14) << "hit " << k;
    const std::size_t count = std::min<std::size_t>(kWindow, expected.size());
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (std::size_t j = expected.size() - count; j < expected.size(); ++j) mean += expected[j] / count;
    expected.push_back(expected.back() - kGain * mean);
  }
  EXPECT_LT(learning.cycles().back().miss_m.norm(), 0.1 * 0.005);  // and it converges
}

// The request's strike fields, checked before anything is computed.
TEST(StrikeLearning, RequestChecksNameTheField) {
  const Robot& robot = test::david_arm();
  const auto field_of = [&](const SimulationRequest& request) {
    try {
      check_simulation_request(robot, request);
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string("none");
  };
  SimulationRequest request = strike_request(-0.5, StrikeLearningParams{Eigen::Vector3d(0.15, -0.02, -0.5), 0.15});
  EXPECT_EQ(field_of(request), "none");
  SimulationRequest no_plate = request;
  no_plate.impacts.reset();
  EXPECT_EQ(field_of(no_plate), "controller.strike");
  SimulationRequest far = request;
  std::get<EnergyPumpingParams>(far.controller.params).strike->target_W = Eigen::Vector3d(2.0, 0.0, -0.5);
  EXPECT_EQ(field_of(far), "controller.strike.target");  // beyond the 0.66 m reach
  SimulationRequest not_finite = request;
  std::get<EnergyPumpingParams>(not_finite.controller.params).strike->target_W(1) = NAN;
  EXPECT_EQ(field_of(not_finite), "controller.strike.target");
  SimulationRequest diverging = request;
  std::get<EnergyPumpingParams>(diverging.controller.params).strike->gain = 2.5;
  EXPECT_EQ(field_of(diverging), "controller.strike.gain");
}

double mean_miss_mm(const std::vector<StrikeCycle>& cycles, std::size_t from, std::size_t to) {
  double sum = 0.0;
  for (std::size_t k = from; k < to; ++k) sum += cycles[k].miss_m.norm();
  return 1e3 * sum / static_cast<double>(to - from);
}

// The study's scenario with impacts (docs/study.md): Energy Pumping on candidate 1's elbow-driven mode at 1 J, the
// plate 1 cm above the palm's low point, 10 s; the target 5 mm in x beside the mean of the hits without learning.
// Measured (default gain 0.15, window 3): the mean miss falls from 2.4 mm over the first third of the hits to 0.45 mm
// over the last, against 5.0 mm without learning; hit by hit (window 1) the 2.1 Hz shoulder mode grows instead.
TEST(StrikeLearning, ConvergesOnTheArmWithImpacts) {
  const Robot& robot = test::david_arm();
  SimulationRequest plain = strike_request(-0.5, StrikeLearningParams{Eigen::Vector3d::Zero(), 0.0});
  plain.initial.mode.energy_J = plain.controller.target->energy_J = 1.0;
  std::get<EnergyPumpingParams>(plain.controller.params).eps = 0.2;
  plain.duration_s = 10.0;
  plain.integrator = {1e-8, 1e-10, 0.01};  // as the energy balance test, so that its bound means something here
  const ModesResult modes = compute_needed_modes(robot, plain, modes_needed(robot, plain));
  PreparedScenario plain_scenario = prepare_scenario(robot, plain, modes);
  const SimulationResult without = run_scenario(plain_scenario, plain, {});
  ASSERT_EQ(without.stop_reason, SimulationStopReason::completed) << without.stop_message;
  const std::size_t hits = without.strike_cycles.size();
  ASSERT_GT(hits, 50u);  // a hit per period, 0.157 s
  Eigen::Vector3d mean_hit = Eigen::Vector3d::Zero();
  for (const StrikeCycle& c : without.strike_cycles) mean_hit += c.p_hit_W / static_cast<double>(hits);

  SimulationRequest learned = plain;
  std::get<EnergyPumpingParams>(learned.controller.params).strike =
      StrikeLearningParams{mean_hit + Eigen::Vector3d(0.005, 0.0, 0.0), StrikeLearningParams{}.gain};
  PreparedScenario learned_scenario = prepare_scenario(robot, learned, modes);
  EXPECT_EQ(learned_scenario.strike_learning->window_hits(), 3);  // 2.1 Hz slowest mode, 6.4 Hz hits
  const SimulationResult with = run_scenario(learned_scenario, learned, {});
  ASSERT_EQ(with.stop_reason, SimulationStopReason::completed) << with.stop_message;
  const std::vector<StrikeCycle>& cycles = with.strike_cycles;
  ASSERT_GT(cycles.size(), 50u);
  const std::size_t third = cycles.size() / 3;
  // The no-learning run's misses measured from the same target.
  double without_last_mm = 0.0;
  for (std::size_t k = hits - third; k < hits; ++k)
    without_last_mm += 1e3 * (learned_scenario.strike_learning->target_W() - without.strike_cycles[k].p_hit_W)
                                 .head<2>().norm() / static_cast<double>(third);
  const double first_mm = mean_miss_mm(cycles, 0, third), last_mm = mean_miss_mm(cycles, cycles.size() - third, cycles.size());
  RecordProperty("mean_miss_mm", std::to_string(first_mm) + " first third, " + std::to_string(last_mm) +
                                     " last third, " + std::to_string(without_last_mm) + " without learning");
  EXPECT_LT(last_mm, 0.5 * first_mm);
  EXPECT_LT(last_mm, 0.25 * without_last_mm);
  // The offset jumps at every hit; the balance holds across them (as test_sim_energy_balance: 1e-4 J at these
  // tolerances, 2e-5 J measured there over 2 s).
  EXPECT_LT(with.metrics.energy_balance_error_J, 1e-4);
}

TEST(StrikeLearning, PlateAxesAreOrthonormalTangents) {
  for (const Eigen::Vector3d& normal : {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0.3, -0.4, 2)}) {
    const Eigen::Matrix<double, 3, 2> axes = plate_axes(normal);
    EXPECT_LT((axes.transpose() * axes - Eigen::Matrix2d::Identity()).norm(), 1e-14);
    EXPECT_LT((axes.transpose() * normal).norm(), 1e-14 * normal.norm());
  }
  const Eigen::Matrix<double, 3, 2> horizontal = plate_axes(Eigen::Vector3d::UnitZ());
  EXPECT_LT((horizontal.col(0) - Eigen::Vector3d::UnitX()).norm(), 1e-15);  // x and y for a horizontal plate
  EXPECT_LT((horizontal.col(1) - Eigen::Vector3d::UnitY()).norm(), 1e-15);
}

}  // namespace
}  // namespace nnm
