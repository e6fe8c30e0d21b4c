// POST /api/plate_sweeps (the plate-height sweep of `nnm sweep-plate`) against `nnm serve` in a subprocess: a plate
// below the palm's reach is never hit, one just above its lowest point is and takes energy at every hit (the plate's own
// dissipation, under Energy Pumping), and bad sweeps are refused by name when posted.
#include <gtest/gtest.h>

#include <algorithm>

#include "tests/server/support/api_helpers.hpp"
#include "tests/server/support/server_process.hpp"

namespace nnm::test {
namespace {

class PlateSweepApi : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    server_ = new ServerProcess(scratch_dir("plate_sweep"), {"--workers", "1", "--max-energy", "5"});
  }
  static void TearDownTestSuite() {
    delete server_;
    server_ = nullptr;
  }
  static unsigned short port() { return server_->port(); }
  static inline ServerProcess* server_ = nullptr;
};

// Energy Pumping on candidate 1's elbow-driven mode at 1 J from its q+, 1.5 s, hits counted from 0. The energy lost per
// hit is the plate's own dissipation (the contact work; the energy the motors pump during a contact is not in it), so it
// is positive whatever the pump does (tests/engine/test_sim_contact_dissipation.cpp checks its closed form).
nlohmann::json sweep(const nlohmann::json& heights) {
  return {{"model", "david_arm"}, {"preset", "candidate 1"}, {"initial", {{"on_generator", 3}, {"energy", 1.0}}},
          {"controller", {{"type", "energy_pumping"}, {"target", {{"generator", 3}, {"energy", 1.0}}}}},
          {"metrics", {{"settle_time", 0.0}, {"power_window", {0.0, 1.5}}}}, {"duration", 1.5}, {"sample_rate", 200.0}, {"heights", heights}};
}

nlohmann::json run_sweep(HttpClient& http, const nlohmann::json& heights) {
  const HttpAnswer posted = http.post("/api/plate_sweeps", sweep(heights));
  EXPECT_EQ(posted.status, 202) << posted.body;
  const std::int64_t job = posted.json()["job"];
  const nlohmann::json status = wait_for_job(http, job, "", std::chrono::seconds(300));
  EXPECT_EQ(status["state"], "done") << status.dump();
  EXPECT_EQ(status["kind"], "plate_sweep");
  const std::string csv = http.get("/api/results/" + std::to_string(job) + ".csv").body;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + static_cast<int>(heights.size()));  // header + a row each
  return http.get("/api/results/" + std::to_string(job)).json();
}

TEST_F(PlateSweepApi, APlateBelowTheReachIsNeverHitOneAboveTheLowestPointIs) {
  HttpClient http(port());
  const nlohmann::json below = run_sweep(http, {-0.75});
  ASSERT_EQ(below["points"].size(), 1u);
  const nlohmann::json& untouched = below["points"][0];
  EXPECT_EQ(untouched["hits"], 0);
  EXPECT_EQ(untouched["peak_force"], 0.0);
  EXPECT_TRUE(untouched["energy_lost_per_hit"].is_null());
  EXPECT_TRUE(untouched["keeps_mode"].get<bool>());  // Energy Pumping without a plate keeps its mode
  const double lowest_m = below["lowest_palm_z"];
  EXPECT_GT(lowest_m, -0.75);
  const nlohmann::json above = run_sweep(http, {lowest_m + 0.005});
  const nlohmann::json& hit = above["points"][0];
  EXPECT_NEAR(hit["above_lowest"].get<double>(), 0.005, 1e-12);
  // The palm touched it (a hit per period, 0.157 s), and the plate took energy at each: the spring-damper's work is
  // positive for any approach (its closed form: test_sim_contact_dissipation), and far below the 1 J of the mode.
  EXPECT_GT(hit["peak_force"].get<double>(), 0.0);
  EXPECT_GE(hit["hits"].get<int>(), 5);
  EXPECT_GT(hit["energy_lost_per_hit"].get<double>(), 0.0);
  EXPECT_LT(hit["energy_lost_per_hit"].get<double>(), 0.5);
  EXPECT_FALSE(hit["keeps_mode"].get<bool>() && hit["distance_to_mode"].get<double>() > 0.02);  // the rule as documented
}

TEST_F(PlateSweepApi, RefusesMissingOrEmptyHeightsByName) {
  HttpClient http(port());
  nlohmann::json body = sweep(nlohmann::json::array());
  const HttpAnswer empty = http.post("/api/plate_sweeps", body);
  EXPECT_TRUE(empty.status == 400 || empty.status == 422) << empty.body;
  EXPECT_EQ(empty.json()["error"]["field"], "heights");
  body.erase("heights");
  const HttpAnswer missing = http.post("/api/plate_sweeps", body);
  EXPECT_EQ(missing.status, 400) << missing.body;
  EXPECT_EQ(missing.json()["error"]["field"], "heights");
}

// heights_above_lowest: measured from the palm's lowest point on the target orbit, never with heights; a count across
// the swing (the page's default) is a whole number of 1 .. 200.
TEST_F(PlateSweepApi, HeightsAboveTheLowestPalmPointAreRunAndNeverMixedWithHeights) {
  HttpClient http(port());
  nlohmann::json both = sweep({-0.5});
  both["heights_above_lowest"] = {0.005};
  const HttpAnswer mixed = http.post("/api/plate_sweeps", both);
  EXPECT_EQ(mixed.status, 422) << mixed.body;
  EXPECT_EQ(mixed.json()["error"]["field"], "heights_above_lowest");
  nlohmann::json counted = sweep({});
  counted.erase("heights");
  counted["heights_across_swing"] = 0;
  const HttpAnswer none = http.post("/api/plate_sweeps", counted);
  EXPECT_EQ(none.status, 422) << none.body;
  EXPECT_EQ(none.json()["error"]["field"], "heights_across_swing");
  counted["heights_across_swing"] = 2.5;
  const HttpAnswer fraction = http.post("/api/plate_sweeps", counted);
  EXPECT_EQ(fraction.status, 400) << fraction.body;
  EXPECT_EQ(fraction.json()["error"]["field"], "heights_across_swing");
  nlohmann::json relative = sweep({});
  relative.erase("heights");
  relative["heights_above_lowest"] = {0.005};
  const HttpAnswer posted = http.post("/api/plate_sweeps", relative);
  ASSERT_EQ(posted.status, 202) << posted.body;
  const nlohmann::json status = wait_for_job(http, posted.json()["job"], "", std::chrono::seconds(300));
  ASSERT_EQ(status["state"], "done") << status.dump();
  const nlohmann::json result = http.get("/api/results/" + std::to_string(posted.json()["job"].get<int>())).json();
  const nlohmann::json& point = result["points"][0];
  EXPECT_NEAR(point["above_lowest"].get<double>(), 0.005, 1e-12);  // z* - lowest, rounded once
  EXPECT_NEAR(point["plate_z"].get<double>(), result["lowest_palm_z"].get<double>() + 0.005, 1e-12);
  EXPECT_GE(point["hits"].get<int>(), 5);  // as the same plate given in the base frame (the test above)
}

// Checked when posted, before a job exists: every height within the arm's reach, a horizontal plate, and the server's
// limits on every mode energy (as for simulations: the initial orbit's too).
TEST_F(PlateSweepApi, RefusesABadSweepWhenPosted) {
  HttpClient http(port());
  const auto refused_field = [&](const nlohmann::json& body) {
    const HttpAnswer answer = http.post("/api/plate_sweeps", body);
    EXPECT_EQ(answer.status, 422) << answer.body;
    return answer.json()["error"]["field"].get<std::string>();
  };
  EXPECT_EQ(refused_field(sweep({-0.5, -3.0})), "heights[1]");  // 3 m below the base: beyond the 0.66 m reach
  nlohmann::json oriented = sweep({-0.5});
  oriented["impacts"] = {{"point", {0.0, 0.0, -0.5}}, {"normal", {0.0, 0.3, 1.0}}};
  EXPECT_EQ(refused_field(oriented), "impacts");
  nlohmann::json energetic = sweep({-0.5});
  energetic["initial"]["energy"] = 6.0;  // above --max-energy 5
  EXPECT_EQ(refused_field(energetic), "initial.energy");
}

}  // namespace
}  // namespace nnm::test
