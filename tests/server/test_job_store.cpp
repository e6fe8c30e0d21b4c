// The SQLite store: requests deduplicated by canonical JSON, states, results; a reopened store finds the results and
// marks what was unfinished interrupted.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "server/store/content_hash.hpp"
#include "server/store/job_store.hpp"
#include "tests/server/support/server_process.hpp"

namespace nnm::store {
namespace {

TEST(JobStore, ResultsSurviveReopeningAndUnfinishedJobsBecomeInterrupted) {
  const std::filesystem::path dir = test::scratch_dir("job_store");
  const std::string request = R"({"model":"m","sigma_deg":5})";
  std::int64_t done_job = 0, running_job = 0, queued_job = 0;
  {
    JobStore store(dir);
    done_job = store.create_job("modes", content_hash(request), request);
    store.set_state(done_job, "running", 0.5, "half", "");
    store.finish(done_job, R"({"answer":42})", "done");
    running_job = store.create_job("modes", content_hash(request + " "), request + " ");
    store.set_state(running_job, "running", 0.25, "a quarter", "");
    queued_job = store.create_job("simulation", content_hash(request), request);
    EXPECT_LT(done_job, running_job);
    EXPECT_LT(running_job, queued_job);
    EXPECT_EQ(store.find_done("modes", content_hash(request), request), done_job);
    EXPECT_FALSE(store.find_done("simulation", content_hash(request), request));  // same text, other kind
  }
  JobStore reopened(dir);
  EXPECT_EQ(reopened.interrupt_unfinished(), 2);
  EXPECT_EQ(reopened.result(done_job), R"({"answer":42})");
  EXPECT_EQ(reopened.job(done_job)->state, "done");
  EXPECT_EQ(reopened.job(running_job)->state, "interrupted");
  EXPECT_EQ(reopened.job(queued_job)->state, "interrupted");
  EXPECT_EQ(reopened.job(queued_job)->kind, "simulation");
  EXPECT_EQ(reopened.job(done_job)->request_json, request);
  EXPECT_FALSE(reopened.result(running_job));
  EXPECT_FALSE(reopened.job(queued_job + 1));
  // A new job after reopening never reuses an id.
  EXPECT_GT(reopened.create_job("modes", content_hash(request), request), queued_job);
}

// A shutdown's partial result: stored with the job interrupted, listed as a result, never a cache hit of its request.
TEST(JobStore, APartialResultIsKeptButNeverFoundAsDone) {
  const std::filesystem::path dir = test::scratch_dir("job_store_partial");
  const std::string request = R"({"model":"m","sigma_deg":7})";
  std::int64_t job = 0;
  {
    JobStore store(dir);
    job = store.create_job("modes", content_hash(request), request);
    store.set_state(job, "running", 0.4, "running", "");
    store.keep_partial(job, R"({"cancelled":true})", 0.4, "stopped");
  }
  JobStore reopened(dir);
  EXPECT_EQ(reopened.interrupt_unfinished(), 0);  // already final
  const std::optional<JobRecord> record = reopened.job(job);
  ASSERT_TRUE(record);
  EXPECT_EQ(record->state, "interrupted");
  EXPECT_TRUE(record->has_result);
  EXPECT_DOUBLE_EQ(record->progress, 0.4);
  EXPECT_GT(record->finished_unix_s, 0.0);
  EXPECT_EQ(reopened.result(job), R"({"cancelled":true})");
  EXPECT_FALSE(reopened.find_done("modes", content_hash(request), request));
  EXPECT_TRUE(reopened.recent_jobs(0, 1).at(0).has_result);
  const std::int64_t unfinished = reopened.create_job("modes", content_hash(request + " "), request + " ");
  EXPECT_FALSE(reopened.job(unfinished)->has_result);
}

TEST(JobStore, StoresErrorsAndFinishTimes) {
  JobStore store(test::scratch_dir("job_store_errors"));
  const std::int64_t job = store.create_job("modes", "h", "{}");
  EXPECT_EQ(store.job(job)->finished_unix_s, 0.0);
  store.set_state(job, "failed", 0.3, "bad", R"({"code":"invalid","message":"m","field":"q_eq_deg"})");
  const JobRecord record = *store.job(job);
  EXPECT_EQ(record.state, "failed");
  EXPECT_DOUBLE_EQ(record.progress, 0.3);
  EXPECT_EQ(nlohmann::json::parse(record.error_json)["field"], "q_eq_deg");
  EXPECT_GT(record.finished_unix_s, record.created_unix_s - 1.0);
}

TEST(ContentHash, IsFnv1a64) {
  // Published FNV-1a 64-bit test vectors (Fowler, Noll, Vo).
  EXPECT_EQ(content_hash(""), "cbf29ce484222325");
  EXPECT_EQ(content_hash("a"), "af63dc4c8601ec8c");
  EXPECT_EQ(content_hash("foobar"), "85944171f73967e8");
}

}  // namespace
}  // namespace nnm::store
