// The plate sweep measures its hits, their energy loss and their peak force in one window (t >= settle_time), and
// refuses a duration that leaves no window.
#include <gtest/gtest.h>

#include <algorithm>

#include <nlohmann/json.hpp>

#include "engine/common/errors.hpp"
#include "engine/sim/plate_sweep.hpp"
#include "server/api/simulation_json.hpp"
#include "support/david_arm.hpp"

namespace nnm {
namespace {

// Energy Pumping on candidate 1's elbow-driven mode at 1 J from its q+ (a hit per period, 0.157 s, on a plate just
// above the palm's lowest point), 1.5 s, hits counted from 0.5 s.
PlateSweepRequest sweep(std::vector<double> heights_m, double duration_s) {
  const nlohmann::json scenario = {
      {"preset", "candidate 1"}, {"initial", {{"on_generator", 3}, {"energy", 1.0}}},
      {"controller", {{"type", "energy_pumping"}, {"target", {{"generator", 3}, {"energy", 1.0}}}}},
      {"metrics", {{"settle_time", 0.5}, {"power_window", {0.5, 1.5}}}}, {"duration", duration_s}, {"sample_rate", 200.0}};
  return {api::simulation_request_from_json(scenario, test::david_arm()), std::move(heights_m)};
}

TEST(PlateSweepWindow, ADurationNotBeyondTheSettleTimeIsRefusedNamingDuration) {
  try {
    check_plate_sweep_request(test::david_arm(), sweep({-0.5}, 0.5));
    ADD_FAILURE() << "accepted a sweep whose hits could never count";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "duration");
  }
}

TEST(PlateSweepWindow, ThePeakForceIsThatOfTheCountedHits) {
  const Robot& robot = test::david_arm();
  const double lowest_m = sweep_plate(robot, sweep({-0.75}, 1.5), {}).lowest_palm_z_m;
  const PlateSweepRequest request = sweep({lowest_m + 0.005}, 1.5);
  const PlateSweepPoint point = sweep_plate(robot, request, {}).points.at(0);
  // The same run by simulate (deterministic: the same contacts) and its hits picked independently of measure().
  SimulationRequest run = request.scenario;
  run.impacts = ImpactParams{};
  run.impacts->plate_height_m = request.plate_heights_m[0];
  const SimulationResult simulated = simulate(robot, run, {});
  double peak_N = 0.0;
  int hits = 0;
  for (const ContactRecord& c : simulated.contacts)
    if (c.ended && c.begin_s >= 0.5) {
      peak_N = std::max(peak_N, c.peak_force_N);
      ++hits;
    }
  ASSERT_GE(hits, 3);  // 1 s of steady state, a hit per 0.157 s period
  EXPECT_EQ(point.hits, hits);
  EXPECT_EQ(point.peak_force_N, peak_N);  // exact: the same numbers, maximised the same way
}

// A plate above the palm's start (known once the mode is) is refused by the height that puts it there, before any
// height's run (none reports progress).
TEST(PlateSweepWindow, AHeightWhoseStartIsInsideThePlateIsRefusedNamingTheHeight) {
  const Robot& robot = test::david_arm();
  const double lowest_m = sweep_plate(robot, sweep({-0.75}, 1.5), {}).lowest_palm_z_m;
  int runs_done = 0;
  SimulationCallbacks callbacks;
  callbacks.on_progress = [&](double, const std::string&) { ++runs_done; };
  try {
    sweep_plate(robot, sweep({lowest_m - 0.01, lowest_m + 0.3}, 1.5), callbacks);
    ADD_FAILURE() << "a start 0.3 m under the plate was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "heights[1]") << e.what();
    EXPECT_NE(std::string(e.what()).find("inside the plate"), std::string::npos) << e.what();
  }
  EXPECT_EQ(runs_done, 0);
}

}  // namespace
}  // namespace nnm
