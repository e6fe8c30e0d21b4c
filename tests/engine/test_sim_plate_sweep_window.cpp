// The plate sweep measures its hits, their energy loss and their peak force in one window (t >= settle_time), and
// refuses a duration that leaves no window; heights above the palm's lowest point are those base-frame heights.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "engine/common/errors.hpp"
#include "engine/dynamics/kinematics.hpp"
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

// The same sweep given above the palm's lowest point and in the base frame: the same runs, so the same numbers exactly
// (the base-frame heights are the relative ones plus the lowest z, the addition the sweep itself does).
TEST(PlateSweepWindow, HeightsAboveTheLowestPalmPointAreTheBaseFrameHeightsTheyName) {
  const Robot& robot = test::david_arm();
  PlateSweepRequest relative = sweep({-0.002, 0.005}, 1.5);
  relative.origin = PlateHeightOrigin::lowest_palm_point;
  const PlateSweepResult above = sweep_plate(robot, relative, {});
  const double lowest_m = above.lowest_palm_z_m;
  const PlateSweepResult base = sweep_plate(robot, sweep({-0.002 + lowest_m, 0.005 + lowest_m}, 1.5), {});
  ASSERT_EQ(above.points.size(), 2u);
  EXPECT_EQ(base.lowest_palm_z_m, lowest_m);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(above.points[k].plate_height_m, base.points[k].plate_height_m);
    EXPECT_EQ(above.points[k].above_lowest_m, base.points[k].above_lowest_m);
    EXPECT_EQ(above.points[k].hits, base.points[k].hits);
    EXPECT_EQ(above.points[k].peak_force_N, base.points[k].peak_force_N);
  }
  EXPECT_EQ(above.points[0].hits, 0);  // 2 mm below the lowest point
  EXPECT_GE(above.points[1].hits, 3);  // 5 mm above it: a hit per 0.157 s period for 1 s
}

TEST(PlateSweepWindow, AHeightAboveTheLowestPointWhoseStartIsInsideIsRefusedNamingIt) {
  PlateSweepRequest relative = sweep({0.0, 0.3}, 1.5);
  relative.origin = PlateHeightOrigin::lowest_palm_point;
  try {
    sweep_plate(test::david_arm(), relative, {});
    ADD_FAILURE() << "a plate 0.3 m above the lowest palm point was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "heights_above_lowest[1]") << e.what();
  }
}

// Across the swing: from 5 mm below the lowest palm point to 5 % of that span below the palm's start, which for a start
// at rest on the orbit is the palm at q+ (computed here by forward kinematics, apart from the sweep's own start).
TEST(PlateSweepWindow, HeightsAcrossTheSwingRunFromBelowTheLowestPointToJustBelowTheStart) {
  const Robot& robot = test::david_arm();
  PlateSweepRequest swing = sweep({}, 1.5);
  swing.origin = PlateHeightOrigin::across_swing;
  swing.swing_height_count = 3;
  const PlateSweepResult result = sweep_plate(robot, swing, {});
  ASSERT_EQ(result.points.size(), 3u);
  Data data(robot.rigid);
  const double start_z_m =
      frame_placement<double>(robot.rigid, data, result.setup.q_plus_rad, robot.tcp_frame).translation.z();
  const double lo_m = result.lowest_palm_z_m - 0.005;
  EXPECT_NEAR(result.points[0].plate_height_m, lo_m, 1e-15);                                   // one subtraction
  EXPECT_NEAR(result.points[2].plate_height_m, start_z_m - 0.05 * (start_z_m - lo_m), 1e-12);  // FK paths' rounding
  EXPECT_NEAR(result.points[1].plate_height_m,
              0.5 * (result.points[0].plate_height_m + result.points[2].plate_height_m), 1e-15);
  EXPECT_GT(start_z_m, result.lowest_palm_z_m);  // so the row reaches into the swing
  EXPECT_EQ(result.points[0].hits, 0);
}

}  // namespace
}  // namespace nnm
