// A damaged store is noticed at start: truncated, a garbage page, flipped bytes in a record, a lost -wal. A damaged
// file is moved aside and a fresh store starts, a store that lost jobs says so, job ids are never reused, and a stored
// result that is not valid JSON is never handed out (its job reads failed, code "damaged", and runs again).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "server/store/content_hash.hpp"
#include "server/store/job_store.hpp"
#include "tests/server/support/file_bytes.hpp"
#include "tests/server/support/server_process.hpp"

namespace nnm::store {
namespace {

using test::read_bytes;
using test::write_bytes;

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

const std::string kRequest = R"({"model":"m","sigma_deg":5})";

std::filesystem::path store_file(const std::filesystem::path& dir) { return dir / "nnmlab.sqlite"; }

// A result with a marker to find its bytes in the file, big enough to span pages.
std::string result_json(int n) { return nlohmann::json({{"n", n}, {"marker", std::string(6000, 'm')}}).dump(); }

// Three jobs (requests 0..2), the first two done; closed, so that everything is in the main file. The last id.
std::int64_t fill_store(const std::filesystem::path& dir) {
  JobStore store(dir);
  std::int64_t last = 0;
  for (int n = 0; n < 3; ++n) {
    const std::string request = kRequest + std::to_string(n);
    last = store.create_job("modes", content_hash(request), request);
    if (n < 2) store.finish(last, result_json(n), "done");
  }
  return last;
}

std::vector<std::filesystem::path> moved_aside(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> found;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().filename().string().rfind("nnmlab.sqlite.damaged-", 0) == 0) found.push_back(entry.path());
  return found;
}

// Opens the store, capturing what it says on stderr.
std::unique_ptr<JobStore> open_store(const std::filesystem::path& dir, std::string& said) {
  testing::internal::CaptureStderr();
  std::unique_ptr<JobStore> store;
  try {
    store = std::make_unique<JobStore>(dir);
  } catch (...) {
    said = testing::internal::GetCapturedStderr();
    throw;
  }
  said = testing::internal::GetCapturedStderr();
  return store;
}

TEST(StoreDamage, ATruncatedStoreStartsEmptyButNeverReusesIds) {
  const std::filesystem::path dir = test::scratch_dir("store_truncated");
  const std::int64_t last = fill_store(dir);
  std::filesystem::resize_file(store_file(dir), 0);
  std::string said;
  const auto store = open_store(dir, said);
  EXPECT_TRUE(contains(said, store_file(dir).string())) << said;
  EXPECT_TRUE(contains(said, "ids up to " + std::to_string(last) + " were handed out")) << said;
  EXPECT_FALSE(store->job(1));
  EXPECT_EQ(store->create_job("modes", "h", kRequest), last + 1);
}

TEST(StoreDamage, AStoreTruncatedBesideItsWalNeverReusesIds) {
  const std::filesystem::path dir = test::scratch_dir("store_truncated_wal");
  fill_store(dir);
  const std::filesystem::path copy = test::scratch_dir("store_truncated_wal_copy");
  std::int64_t last = 0;
  {
    JobStore store(dir);
    last = store.create_job("modes", "h", kRequest);
    // Killed with the new job only in the -wal; then the main file is truncated.
    for (const char* name : {"nnmlab.sqlite-wal", "nnmlab.last-job-id"}) std::filesystem::copy_file(dir / name, copy / name);
    std::ofstream(store_file(copy), std::ios::binary);
  }
  std::string said;
  const auto store = open_store(copy, said);
  EXPECT_TRUE(contains(said, store_file(copy).string())) << said;
  EXPECT_EQ(store->create_job("modes", "h2", kRequest + "x"), last + 1);
}

TEST(StoreDamage, AStoreThatLostItsWalKeepsItsResultsAndNeverReusesIds) {
  const std::filesystem::path dir = test::scratch_dir("store_lost_wal");
  const std::int64_t checkpointed = fill_store(dir);
  const std::filesystem::path copy = test::scratch_dir("store_lost_wal_copy");
  std::int64_t last = 0;
  {
    JobStore store(dir);
    last = store.create_job("modes", "h", kRequest);
    // The process dies here (kill -9): the new job is only in the -wal, which is then lost.
    std::filesystem::copy_file(store_file(dir), store_file(copy));
    std::filesystem::copy_file(dir / "nnmlab.last-job-id", copy / "nnmlab.last-job-id");
  }
  ASSERT_GT(last, checkpointed);
  std::string said;
  const auto store = open_store(copy, said);
  EXPECT_TRUE(contains(said, "knows job ids up to " + std::to_string(checkpointed) + " but ids up to " + std::to_string(last))) << said;
  EXPECT_TRUE(moved_aside(copy).empty());
  EXPECT_EQ(store->result(1), result_json(0));
  EXPECT_EQ(store->create_job("modes", "h2", kRequest + "x"), last + 1);
}

TEST(StoreDamage, AGarbagePageMovesTheFileAsideAndAFreshStoreContinuesTheIds) {
  for (const std::size_t page : {0, 1}) {
    const std::filesystem::path dir = test::scratch_dir("store_garbage_page");
    const std::int64_t last = fill_store(dir);
    std::string bytes = read_bytes(store_file(dir));
    ASSERT_GT(bytes.size(), (page + 1) * 4096);
    for (std::size_t i = 0; i < 4096; ++i) bytes[page * 4096 + i] = static_cast<char>((i * 37 + 11) & 0xff);
    write_bytes(store_file(dir), bytes);
    std::string said;
    const auto store = open_store(dir, said);
    const std::vector<std::filesystem::path> aside = moved_aside(dir);
    ASSERT_EQ(aside.size(), 1u) << said;
    EXPECT_EQ(read_bytes(aside[0]), bytes);
    EXPECT_TRUE(contains(said, store_file(dir).string() + "' is damaged")) << said;
    EXPECT_TRUE(contains(said, aside[0].string())) << said;
    EXPECT_FALSE(store->job(1));
    EXPECT_EQ(store->create_job("modes", "h", kRequest), last + 1) << "page " << page + 1;
  }
}

TEST(StoreDamage, ADamagedStoreWithoutAKnownLastIdRefusesToStart) {
  const std::filesystem::path dir = test::scratch_dir("store_refused");
  fill_store(dir);
  std::string bytes = read_bytes(store_file(dir));
  std::fill(bytes.begin(), bytes.begin() + 4096, '\xff');  // the header: nothing is readable
  write_bytes(store_file(dir), bytes);
  std::filesystem::remove(dir / "nnmlab.last-job-id");
  std::string said;
  try {
    open_store(dir, said);
    ADD_FAILURE() << "started";
  } catch (const StoreError& e) {
    EXPECT_TRUE(contains(e.what(), store_file(dir).string() + "' is damaged")) << e.what();
    EXPECT_TRUE(contains(e.what(), "last job id used is unknown")) << e.what();
  }
  EXPECT_TRUE(moved_aside(dir).empty());
  EXPECT_EQ(read_bytes(store_file(dir)), bytes);
}

TEST(StoreDamage, ANewerSchemaVersionRefusesToStartAndAnOldUnversionedStoreOpens) {
  const std::filesystem::path dir = test::scratch_dir("store_version");
  const std::int64_t last = fill_store(dir);
  std::filesystem::remove(dir / "nnmlab.last-job-id");
  Database(store_file(dir)).exec("PRAGMA user_version = 0");  // as written before versions were recorded
  {
    std::string said;
    const auto store = open_store(dir, said);
    EXPECT_EQ(said, "");
    EXPECT_EQ(store->result(1), result_json(0));
    EXPECT_EQ(store->create_job("modes", "h", kRequest), last + 1);
  }
  Database(store_file(dir)).exec("PRAGMA user_version = 7");
  std::string said;
  try {
    open_store(dir, said);
    ADD_FAILURE() << "started";
  } catch (const StoreError& e) {
    EXPECT_TRUE(contains(e.what(), "schema version 7")) << e.what();
  }
  EXPECT_TRUE(moved_aside(dir).empty());
}

TEST(StoreDamage, AResultWithFlippedBytesIsNeverServedAndItsJobRunsAgain) {
  const std::filesystem::path dir = test::scratch_dir("store_flipped");
  fill_store(dir);
  std::string bytes = read_bytes(store_file(dir));
  // 200 in a row lie on one page (an overflow page starts with a 4-byte pointer): flipping stays in the payload.
  const std::size_t marker = bytes.find(std::string(200, 'm'));
  ASSERT_NE(marker, std::string::npos);
  for (std::size_t i = 0; i < 50; ++i) bytes[marker + 2 * i] = static_cast<char>(0xff - i);  // neither UTF-8 nor JSON
  write_bytes(store_file(dir), bytes);
  std::string said;
  const auto store = open_store(dir, said);
  EXPECT_EQ(said, "");  // a record's content is no structural damage: quick_check passes
  std::vector<std::int64_t> damaged;
  for (std::int64_t job : {1, 2}) {
    testing::internal::CaptureStderr();
    const std::optional<std::string> result = store->result(job);
    said = testing::internal::GetCapturedStderr();
    if (result) {
      EXPECT_TRUE(nlohmann::json::accept(*result));
      continue;
    }
    damaged.push_back(job);
    EXPECT_TRUE(contains(said, "result of job " + std::to_string(job) + " was damaged")) << said;
    const JobRecord record = *store->job(job);
    EXPECT_EQ(record.state, "failed");
    EXPECT_EQ(nlohmann::json::parse(record.error_json)["code"], "damaged");
    const std::string request = kRequest + std::to_string(job - 1);
    EXPECT_FALSE(store->find_done("modes", content_hash(request), request));  // so it is computed again
    testing::internal::CaptureStderr();
    EXPECT_FALSE(store->result(job));
    EXPECT_EQ(testing::internal::GetCapturedStderr(), "");  // reported once
  }
  EXPECT_EQ(damaged.size(), 1u);
}

TEST(StoreDamage, AJobWithADamagedErrorReadsFailedDamaged) {
  const std::filesystem::path dir = test::scratch_dir("store_flipped_error");
  {
    JobStore store(dir);
    const std::int64_t job = store.create_job("modes", "h", kRequest);
    store.set_state(job, "failed", 0.5, "bad", nlohmann::json({{"code", "invalid"}, {"message", std::string(200, 'e')}}).dump());
  }
  std::string bytes = read_bytes(store_file(dir));
  const std::size_t marker = bytes.find(std::string(100, 'e'));
  ASSERT_NE(marker, std::string::npos);
  bytes[marker + 10] = '\x80';
  bytes[marker + 11] = '"';
  write_bytes(store_file(dir), bytes);
  JobStore store(dir);
  testing::internal::CaptureStderr();
  const std::optional<JobRecord> record = store.job(1);
  const std::string said = testing::internal::GetCapturedStderr();
  EXPECT_TRUE(contains(said, "error of job 1 was damaged")) << said;
  ASSERT_TRUE(record);
  EXPECT_EQ(record->state, "failed");
  EXPECT_EQ(nlohmann::json::parse(record->error_json, nullptr, false).value("code", ""), "damaged");
}

}  // namespace
}  // namespace nnm::store
