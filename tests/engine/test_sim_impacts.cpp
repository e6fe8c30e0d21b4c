// Impacts (study 4.3, physics.md 4) on candidate 1's elbow-driven mode under Energy Pumping: a plate 1 cm above the
// palm's natural low point makes the palm's position at the hits vary much more than at the free motion's rest points
// (the study saw about 15x), and the plate only ever pushes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "engine/sim/run_scenario.hpp"
#include "engine/sim/scenario_setup.hpp"
#include "support/fixtures.hpp"

namespace nnm {
namespace {

TEST(Impacts, PalmVarianceGrowsAndTheContactForceNeverPulls) {
  const Robot robot = load_robot(test::david_dir() / "david_arm.json");
  const Preset& preset = robot.preset("candidate 1");
  const ModeTarget mode{3, 1.0};  // elbow-driven, 6 Hz
  SimulationRequest request;
  request.setup.sigma_rad = preset.sigma_rad;
  request.setup.q_eq_rad = preset.q_eq_rad;
  request.initial.kind = InitialState::Kind::on_generator;
  request.initial.mode = mode;
  request.controller.params.emplace<EnergyPumpingParams>();  // not `= {}`: gcc 12 -O2 warns of the unset strike's flag
  request.controller.target = mode;
  request.duration_s = 10.0;
  request.sample_rate_Hz = 500.0;
  const ModesResult modes = compute_needed_modes(robot, request, modes_needed(robot, request));
  PreparedScenario free_scenario = prepare_scenario(robot, request, modes);
  const double palm_low_m = free_scenario.target->orbit.p_WTcp_m.row(2).minCoeff();
  const SimulationResult free = run_scenario(free_scenario, request, {});

  SimulationRequest hitting = request;
  hitting.impacts = ImpactParams{palm_low_m + 0.01, 6000.0, 2000.0};
  PreparedScenario hit_scenario = prepare_scenario(robot, hitting, modes);
  const SimulationResult hit = run_scenario(hit_scenario, hitting, {});
  ASSERT_EQ(hit.stop_reason, SimulationStopReason::completed) << hit.stop_message;

  // A hit per period (0.16 s): contact begins and ends in turn, found by root finding.
  int begins = 0, ends = 0;
  for (const SimulationEvent& e : hit.events) {
    begins += e.kind == SimulationEventKind::contact_begin;
    ends += e.kind == SimulationEventKind::contact_end;
  }
  EXPECT_GT(begins, 50);
  EXPECT_LE(std::abs(begins - ends), 1);
  // Never pulling, and pushing hard at the hits (K (z* - z) + d |z'| ~ 100 .. 1000 N).
  double min_force = 0.0, max_force = 0.0;
  for (const SimulationFrame& f : hit.frames) {
    min_force = std::min(min_force, f.contact_force_N);
    max_force = std::max(max_force, f.contact_force_N);
  }
  EXPECT_GE(min_force, 0.0);
  EXPECT_GT(max_force, 100.0);
  // Palm spread: at the downward crossings of z* with impacts, at the low rest points without; both over 5 .. 10 s.
  ASSERT_GT(free.metrics.palm_samples, 20);
  ASSERT_GT(hit.metrics.palm_samples, 20);
  const double free_spread = free.metrics.palm_var_xy_m2.sum(), hit_spread = hit.metrics.palm_var_xy_m2.sum();
  // Measured: 1.9e-9 -> 1.8e-7 m^2 (about 100x, mostly in y); the study: about 15x.
  EXPECT_GT(hit_spread, 10.0 * free_spread);
  std::ostringstream record;
  record << free_spread << " -> " << hit_spread << " m^2";
  RecordProperty("palm_variance_xy_sum", record.str());
}

}  // namespace
}  // namespace nnm
