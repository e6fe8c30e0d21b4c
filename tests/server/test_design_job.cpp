// POST /api/designs against `nnm serve` in a subprocess (docs/api.md): a small design runs as a job whose result is
// what `nnm design` writes, with a CSV of the candidates and a cache hit on the same spec; a bad spec is refused before
// it becomes a job, naming its field.
#include <gtest/gtest.h>

#include "tests/server/support/api_helpers.hpp"
#include "tests/server/support/server_process.hpp"

namespace nnm::test {
namespace {

// One free variable (the elbow's sigma), two samples, a short polish, a small energy: a few seconds.
nlohmann::json small_design() {
  return nlohmann::json::parse(R"({"model": "david_arm", "sigma_deg": [5, 5, 5, [4, 6]], "q_eq_deg": [-26, 9, 7.5, 79],
      "target": {"energy": 0.02, "frequency_hz": 6, "palm_direction": [0, 0, 1], "generators": [3]},
      "samples": 2, "refine": 1, "polish_evaluations": 3})");
}

TEST(DesignJob, RunsAsAJobWithCsvAndCacheHit) {
  ServerProcess server(scratch_dir("design_job"), {"--workers", "1"});
  HttpClient http(server.port());
  const HttpAnswer posted = http.post("/api/designs", small_design());
  ASSERT_EQ(posted.status, 202) << posted.body;
  const std::int64_t job = posted.json()["job"];
  const nlohmann::json status = wait_for_job(http, job);
  ASSERT_EQ(status["state"], "done") << status.dump();
  EXPECT_EQ(status["kind"], "design");
  const nlohmann::json listed = http.get("/api/jobs?job=" + std::to_string(job)).json()["jobs"];
  ASSERT_EQ(listed.size(), 1u);
  EXPECT_EQ(listed[0]["setup"], "design, 2 samples, target 0.02 J, 6 Hz");
  const nlohmann::json result = http.get("/api/results/" + std::to_string(job)).json();
  ASSERT_TRUE(result["found"].get<bool>()) << result["message"];
  ASSERT_FALSE(result["candidates"].empty());
  EXPECT_EQ(result["candidates"][0]["generator"], 3);
  EXPECT_GE(result["samples"].size(), 2u);
  const std::string csv = http.get("/api/results/" + std::to_string(job) + ".csv").body;
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')), result["candidates"].size() + 1);
  const HttpAnswer cached = http.post("/api/designs", small_design());
  ASSERT_EQ(cached.status, 200) << cached.body;
  EXPECT_EQ(cached.json()["job"], job);

  nlohmann::json bad = small_design();
  bad["target"]["palm_direction"] = {0, 0, 0};
  const HttpAnswer refused = http.post("/api/designs", bad);
  EXPECT_EQ(refused.status, 422) << refused.body;
  EXPECT_EQ(refused.json()["error"]["field"], "target.palm_direction") << refused.body;
  bad = small_design();
  bad["target"]["colour"] = "red";
  EXPECT_EQ(http.post("/api/designs", bad).json()["error"]["field"], "target.colour");
}

}  // namespace
}  // namespace nnm::test
