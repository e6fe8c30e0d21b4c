// GET /api/jobs: the job history, newest first, paged by offset and limit, each job with its setup in one line.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "server/store/job_store.hpp"
#include "tests/server/support/api_helpers.hpp"
#include "tests/server/support/server_process.hpp"

namespace nnm::test {
namespace {

TEST(JobStoreListing, RecentJobsAreNewestFirstAndPaged) {
  store::JobStore store(scratch_dir("jobs_listing_store"));
  std::vector<std::int64_t> ids;
  for (int i = 0; i < 5; ++i) ids.push_back(store.create_job("modes", "h" + std::to_string(i), "{\"n\":" + std::to_string(i) + "}"));
  const std::vector<store::JobRecord> first = store.recent_jobs(0, 2);
  ASSERT_EQ(first.size(), 2u);
  EXPECT_EQ(first[0].id, ids[4]);
  EXPECT_EQ(first[1].id, ids[3]);
  EXPECT_EQ(first[0].request_json, "{\"n\":4}");
  const std::vector<store::JobRecord> last = store.recent_jobs(4, 2);
  ASSERT_EQ(last.size(), 1u);
  EXPECT_EQ(last[0].id, ids[0]);
  EXPECT_TRUE(store.recent_jobs(5, 2).empty());
}

class JobsListing : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { server_ = new ServerProcess(scratch_dir("jobs_listing")); }
  static void TearDownTestSuite() {
    delete server_;
    server_ = nullptr;
  }
  static inline ServerProcess* server_ = nullptr;
};

TEST_F(JobsListing, ListsJobsNewestFirstWithKindModelSetupStateAndTimes) {
  HttpClient http(server_->port());
  std::vector<std::int64_t> ids;
  for (const double duration_s : {0.2, 0.3, 0.4}) ids.push_back(http.post("/api/simulations", quick_simulation(duration_s)).json()["job"]);
  for (const std::int64_t id : ids) wait_for_job(http, id);

  const nlohmann::json page = http.get("/api/jobs?offset=0&limit=2").json();
  ASSERT_EQ(page["jobs"].size(), 2u) << page.dump();
  EXPECT_EQ(page["jobs"][0]["job"], ids[2]);
  EXPECT_EQ(page["jobs"][1]["job"], ids[1]);
  EXPECT_EQ(page["next_offset"], 2);
  const nlohmann::json& newest = page["jobs"][0];
  EXPECT_EQ(newest["kind"], "simulation");
  EXPECT_EQ(newest["model"], "david_arm");
  EXPECT_EQ(newest["state"], "done");
  EXPECT_EQ(newest["result"], "/api/results/" + std::to_string(ids[2]));
  const std::string setup = newest["setup"];
  EXPECT_NE(setup.find("pd_hold"), std::string::npos) << setup;
  EXPECT_NE(setup.find("0.4 s"), std::string::npos) << setup;
  EXPECT_NE(setup.find("sigma "), std::string::npos) << setup;
  EXPECT_GE(newest["finished_unix_s"].get<double>(), newest["created_unix_s"].get<double>());

  const nlohmann::json rest = http.get("/api/jobs?offset=2&limit=2").json();
  ASSERT_EQ(rest["jobs"].size(), 1u) << rest.dump();
  EXPECT_EQ(rest["jobs"][0]["job"], ids[0]);
  EXPECT_TRUE(rest["next_offset"].is_null());
  EXPECT_EQ(http.get("/api/jobs").json()["limit"], 20);  // the default page
  const nlohmann::json one = http.get("/api/jobs?job=" + std::to_string(ids[1])).json();
  ASSERT_EQ(one["jobs"].size(), 1u) << one.dump();
  EXPECT_EQ(one["jobs"][0]["job"], ids[1]);
  EXPECT_NE(one["jobs"][0]["setup"].get<std::string>().find("0.3 s"), std::string::npos) << one.dump();
  EXPECT_TRUE(http.get("/api/jobs?job=" + std::to_string(ids[2] + 100)).json()["jobs"].empty());
}

TEST_F(JobsListing, SummarisesThePlateOfASimulationWithImpactsFromItsPointAndNormal) {
  HttpClient http(server_->port());
  nlohmann::json request = quick_simulation(0.2);
  request["impacts"] = {{"z", -0.75}};  // stored canonically as point (0, 0, -0.75) and normal (0, 0, 1)
  const std::int64_t id = http.post("/api/simulations", request).json()["job"];
  wait_for_job(http, id);
  const std::string setup = http.get("/api/jobs?job=" + std::to_string(id)).json()["jobs"][0]["setup"];
  EXPECT_NE(setup.find("plate through (0/0/-0.75) m, normal (0/0/1)"), std::string::npos) << setup;
}

TEST_F(JobsListing, RejectsBadPagingNamingTheParameter) {
  HttpClient http(server_->port());
  const auto error_of = [&](const std::string& target, int status) {
    const HttpAnswer answer = http.get(target);
    EXPECT_EQ(answer.status, status) << target << ": " << answer.body;
    return answer.json()["error"];
  };
  EXPECT_EQ(error_of("/api/jobs?limit=0", 422)["field"], "limit");
  EXPECT_EQ(error_of("/api/jobs?limit=101", 422)["field"], "limit");  // at most 100 jobs per query
  EXPECT_EQ(error_of("/api/jobs?offset=-1", 422)["field"], "offset");
  EXPECT_EQ(error_of("/api/jobs?limit=ten", 400)["code"], "wrong_type");
  EXPECT_EQ(error_of("/api/jobs?limit=", 400)["field"], "limit");
  EXPECT_EQ(error_of("/api/jobs?page=2", 400)["code"], "unknown_field");
  EXPECT_EQ(error_of("/api/jobs?limit=%2", 400)["field"], "limit");         // a malformed escape
  EXPECT_EQ(error_of("/api/jobs?limit=%31%30%31", 422)["field"], "limit");  // "101", decoded before it is read
  const HttpAnswer escaped = http.get("/api/jobs?%6Cimit=%32");             // "limit=2"
  EXPECT_EQ(escaped.status, 200) << escaped.body;
  EXPECT_EQ(escaped.json()["limit"], 2);
}

}  // namespace
}  // namespace nnm::test
