// POST /api/designs against `nnm serve` in a subprocess (docs/api.md): a small design runs as a job whose result is
// what `nnm design` writes, with a CSV of the candidates and a cache hit on the same spec; a bad spec is refused before
// it becomes a job, naming its field; every evaluation is streamed as a design_sample message; a grid sweep evaluates
// every grid point.
#include <gtest/gtest.h>

#include <limits>
#include <map>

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
  EXPECT_EQ(result["spec"], small_design());  // kept as posted: a reopened design refills its form in any browser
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

// The design_sample messages of `job` up to its end message.
std::vector<nlohmann::json> design_samples_streamed(WsClient& client, std::int64_t job) {
  client.send({{"type", "subscribe"}, {"job", job}});
  std::vector<nlohmann::json> samples;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < deadline) {
    const std::optional<WsMessage> message = client.read(std::chrono::milliseconds(1000));
    if (!message) {
      if (client.closed()) break;
      continue;
    }
    const nlohmann::json json = message->json();
    if (json["type"] == "design_sample") samples.push_back(json);
    if (json["type"] == "end") break;
  }
  return samples;
}

TEST(DesignJob, StreamsEveryEvaluationInOrderWithNewBestOnTheImprovingOnes) {
  ServerProcess server(scratch_dir("design_ws"), {"--workers", "1"});
  HttpClient http(server.port());
  WsClient client(server.port());
  nlohmann::json spec = small_design();
  spec["samples"] = 4;
  spec["continued"] = 2;
  const HttpAnswer posted = http.post("/api/designs", spec);
  ASSERT_EQ(posted.status, 202) << posted.body;
  const std::int64_t job = posted.json()["job"];
  const std::vector<nlohmann::json> streamed = design_samples_streamed(client, job);
  const nlohmann::json result = http.get("/api/results/" + std::to_string(job)).json();
  const nlohmann::json& samples = result["samples"];
  ASSERT_GT(samples.size(), 4u) << "no polish evaluation";

  // One message per evaluation: a screened setup once, again when continued; a polish evaluation once. The last one
  // of each setup is exactly the result's sample.
  std::map<int, std::vector<nlohmann::json>> by_index;
  for (const nlohmann::json& m : streamed) {
    EXPECT_EQ(m["job"], job);
    by_index[m["sample"]["index"]].push_back(m["sample"]);
  }
  ASSERT_EQ(by_index.size(), samples.size());
  for (const nlohmann::json& s : samples) {
    const int index = s["index"];
    const bool screened_and_continued = index < 4 && s["continued"].get<bool>();
    ASSERT_EQ(by_index[index].size(), screened_and_continued ? 2u : 1u) << "setup " << index;
    EXPECT_EQ(by_index[index].back(), s) << "setup " << index;
  }
  // In evaluation order: the whole screen, then the continuations, then the polish (indices from 4 on; its first
  // evaluations, the probes, run at once on the job's threads, so they may arrive in any order).
  std::size_t m = 0;
  while (m < streamed.size() && !streamed[m]["sample"]["continued"].get<bool>()) ++m;
  EXPECT_EQ(m, 4u);
  bool polish_began = false;
  for (; m < streamed.size(); ++m) {
    const nlohmann::json& s = streamed[m]["sample"];
    EXPECT_TRUE(s["continued"].get<bool>());
    if (s["index"].get<int>() >= 4) polish_began = true;
    else EXPECT_FALSE(polish_began) << "a continuation after the polish began";
  }
  // new_best exactly on the evaluations that lower the best score so far; the last one has the lowest score of all.
  std::optional<double> best;
  for (const nlohmann::json& message : streamed) {
    const nlohmann::json& mode = message["sample"]["mode"];
    const bool improves = !mode.is_null() && (!best || mode["score"].get<double>() < *best);
    if (improves) best = mode["score"].get<double>();
    EXPECT_EQ(message["new_best"].get<bool>(), improves) << message.dump();
  }
  ASSERT_TRUE(best.has_value());
  double lowest = std::numeric_limits<double>::infinity();
  for (const nlohmann::json& s : samples)
    if (!s["mode"].is_null()) lowest = std::min(lowest, s["mode"]["score"].get<double>());
  EXPECT_EQ(*best, lowest);
}

// The elbow's sigma over three values, ends included, at the generator of small_design: every point continued.
nlohmann::json small_grid() {
  nlohmann::json spec = small_design();
  for (const char* key : {"samples", "refine", "polish_evaluations"}) spec.erase(key);
  spec["grid"] = {3};
  return spec;
}

TEST(DesignJob, GridSweepContinuesEveryPointWithItsGridIndex) {
  ServerProcess server(scratch_dir("design_grid"), {"--workers", "1"});
  HttpClient http(server.port());
  const HttpAnswer posted = http.post("/api/designs", small_grid());
  ASSERT_EQ(posted.status, 202) << posted.body;
  const std::int64_t job = posted.json()["job"];
  ASSERT_EQ(wait_for_job(http, job)["state"], "done");
  const nlohmann::json result = http.get("/api/results/" + std::to_string(job)).json();
  const nlohmann::json& samples = result["samples"];
  ASSERT_EQ(samples.size(), 3u);
  const double sigma_deg[] = {4.0, 5.0, 6.0};
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(samples[i]["grid_index"], nlohmann::json::array({i}));
    EXPECT_TRUE(samples[i]["continued"].get<bool>());
    EXPECT_NEAR(samples[i]["sigma_deg"][3].get<double>(), sigma_deg[i], 1e-12);
  }
  EXPECT_EQ(result["timing"]["evaluations"], 3);
  ASSERT_TRUE(result["found"].get<bool>()) << result["message"];
  for (std::size_t c = 1; c < result["candidates"].size(); ++c)
    EXPECT_LE(result["candidates"][c - 1]["score"].get<double>(), result["candidates"][c]["score"].get<double>());
  const std::string csv = http.get("/api/results/" + std::to_string(job) + ".csv").body;
  EXPECT_EQ(csv.rfind("grid_i,index,generator,", 0), 0u) << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);

  nlohmann::json bad = small_grid();
  bad["grid"] = {3, 3};
  const HttpAnswer refused = http.post("/api/designs", bad);
  EXPECT_EQ(refused.status, 422) << refused.body;
  EXPECT_EQ(refused.json()["error"]["field"], "grid") << refused.body;
  bad = small_grid();
  bad["samples"] = 8;
  EXPECT_EQ(http.post("/api/designs", bad).json()["error"]["field"], "samples");
}

}  // namespace
}  // namespace nnm::test
