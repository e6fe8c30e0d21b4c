#include "server/store/job_store.hpp"

#include <algorithm>
#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>

#include "server/api/errors_json.hpp"
#include "server/store/store_check.hpp"

namespace nnm::store {
namespace {

double unix_now_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::filesystem::path database_path(const std::filesystem::path& data_dir) {
  std::filesystem::create_directories(data_dir);
  return data_dir / "nnmlab.sqlite";
}

void warn(const std::string& line) { std::cerr << "nnm serve: warning: " << line << "\n"; }

std::string quoted(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

// The last job id ever handed out, after checking the store file: a damaged file is moved aside (so that a fresh store
// starts), a store that lost jobs is reported; throws StoreError when the last id is unknown.
std::int64_t checked_last_job_id(const std::filesystem::path& file, const IdHighWater& high_water) {
  const std::optional<std::int64_t> recorded = high_water.read();
  if (high_water.exists() && !recorded) warn(quoted(high_water.path()) + " does not hold a job id; ignored");
  const StoreInspection found = std::filesystem::exists(file) ? inspect_store(file) : StoreInspection{};
  if (found.damage) {
    const std::optional<std::int64_t> salvaged = salvage_last_job_id(file);
    if (!recorded && !salvaged)
      throw StoreError(quoted(file) + " is damaged (" + *found.damage + ") and the last job id used is unknown (" +
                       quoted(high_water.path()) + " is missing): not starting, new jobs could reuse ids; move the file "
                       "away and write the last id used into " + quoted(high_water.path()) + " to start afresh");
    const std::int64_t last = std::max(recorded.value_or(0), salvaged.value_or(0));
    const std::filesystem::path aside = move_aside(file);
    warn(quoted(file) + " is damaged (" + *found.damage + "): moved it (with its -wal and -shm) to " + quoted(aside) +
         "; starting a fresh store, new job ids start at " + std::to_string(last + 1));
    return last;
  }
  if (recorded && *recorded > found.last_job_id)
    warn(quoted(file) + " knows job ids up to " + std::to_string(found.last_job_id) + " but ids up to " +
         std::to_string(*recorded) + " were handed out (the file was truncated, replaced by an older copy or lost its -wal): "
         "those jobs are gone; new job ids start at " + std::to_string(*recorded + 1));
  return std::max(recorded.value_or(0), found.last_job_id);
}

constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS requests (
  id INTEGER PRIMARY KEY,
  kind TEXT NOT NULL,
  hash TEXT NOT NULL,
  canonical TEXT NOT NULL,
  UNIQUE (kind, canonical));
CREATE INDEX IF NOT EXISTS requests_by_hash ON requests (kind, hash);
CREATE TABLE IF NOT EXISTS jobs (
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  request INTEGER NOT NULL REFERENCES requests (id),
  state TEXT NOT NULL,
  progress REAL NOT NULL DEFAULT 0,
  message TEXT NOT NULL DEFAULT '',
  error TEXT,
  created_s REAL NOT NULL,
  finished_s REAL);
CREATE INDEX IF NOT EXISTS jobs_by_request ON jobs (request, state);
CREATE TABLE IF NOT EXISTS results (
  job INTEGER PRIMARY KEY REFERENCES jobs (id),
  json TEXT NOT NULL);
)sql";

}  // namespace

JobStore::JobStore(const std::filesystem::path& data_dir)
    : file_(database_path(data_dir)),
      high_water_(data_dir / "nnmlab.last-job-id"),
      next_job_id_(checked_last_job_id(file_, high_water_) + 1),
      db_(file_) {
  db_.exec("PRAGMA journal_mode = WAL");
  // WAL + NORMAL: a commit survives the process being killed (not a power cut, which may lose the last ones).
  db_.exec("PRAGMA synchronous = NORMAL");
  db_.exec("PRAGMA foreign_keys = ON");
  db_.exec(kSchema);
  db_.exec("PRAGMA user_version = " + std::to_string(kSchemaVersion));
  if (high_water_.read() != next_job_id_ - 1) high_water_.write(next_job_id_ - 1);
}

int JobStore::interrupt_unfinished() {
  std::lock_guard lock(mutex_);
  Statement update(db_, "UPDATE jobs SET state = 'interrupted', message = 'the server stopped before this job finished', "
                        "finished_s = ? WHERE state IN ('queued', 'running')");
  update.bind(1, unix_now_s()).step();
  return db_.changes();
}

std::optional<std::int64_t> JobStore::find_done(const std::string& kind, const std::string& hash, const std::string& canonical_json) {
  std::lock_guard lock(mutex_);
  Statement query(db_, "SELECT jobs.id FROM jobs JOIN requests ON jobs.request = requests.id "
                       "WHERE requests.kind = ? AND requests.hash = ? AND requests.canonical = ? AND jobs.state = 'done' "
                       "ORDER BY jobs.id DESC LIMIT 1");
  query.bind(1, kind).bind(2, hash).bind(3, canonical_json);
  if (!query.step()) return std::nullopt;
  return query.column_int(0);
}

std::int64_t JobStore::create_job(const std::string& kind, const std::string& hash, const std::string& canonical_json) {
  std::lock_guard lock(mutex_);
  Transaction transaction(db_);
  Statement insert_request(db_, "INSERT INTO requests (kind, hash, canonical) VALUES (?, ?, ?) ON CONFLICT DO NOTHING");
  insert_request.bind(1, kind).bind(2, hash).bind(3, canonical_json).step();
  Statement find_request(db_, "SELECT id FROM requests WHERE kind = ? AND canonical = ?");
  find_request.bind(1, kind).bind(2, canonical_json);
  if (!find_request.step()) throw SqliteError("request row vanished");
  const std::int64_t request = find_request.column_int(0);
  const std::int64_t job = next_job_id_;
  Statement insert_job(db_, "INSERT INTO jobs (id, request, state, created_s) VALUES (?, ?, 'queued', ?)");
  insert_job.bind(1, job).bind(2, request).bind(3, unix_now_s()).step();
  // Recorded before the commit: every id in the store (or handed out) is at most the high-water mark.
  high_water_.write(job);
  transaction.commit();
  ++next_job_id_;
  return job;
}

void JobStore::set_state(std::int64_t job, const std::string& state, double progress, const std::string& message,
                         const std::string& error_json) {
  std::lock_guard lock(mutex_);
  const bool finished = state != "queued" && state != "running";
  Statement update(db_, "UPDATE jobs SET state = ?, progress = ?, message = ?, error = ?, finished_s = ? WHERE id = ?");
  update.bind(1, state).bind(2, progress).bind(3, message);
  if (error_json.empty()) update.bind_null(4);
  else update.bind(4, error_json);
  if (finished) update.bind(5, unix_now_s());
  else update.bind_null(5);
  update.bind(6, job).step();
}

void JobStore::finish(std::int64_t job, const std::string& result_json, const std::string& message) {
  store_result(job, result_json, "done", 1.0, message);
}

void JobStore::keep_partial(std::int64_t job, const std::string& result_json, double progress,
                            const std::string& message) {
  store_result(job, result_json, "interrupted", progress, message);
}

void JobStore::store_result(std::int64_t job, const std::string& result_json, const char* state, double progress,
                            const std::string& message) {
  std::lock_guard lock(mutex_);
  Transaction transaction(db_);
  Statement insert(db_, "INSERT OR REPLACE INTO results (job, json) VALUES (?, ?)");
  insert.bind(1, job).bind(2, result_json).step();
  Statement update(db_, "UPDATE jobs SET state = ?, progress = ?, message = ?, error = NULL, finished_s = ? WHERE id = ?");
  update.bind(1, std::string(state)).bind(2, progress).bind(3, message).bind(4, unix_now_s()).bind(5, job).step();
  transaction.commit();
}

namespace {

constexpr const char* kJobRecordSelect =
    "SELECT jobs.id, requests.kind, jobs.state, jobs.progress, jobs.message, jobs.error, requests.canonical, "
    "jobs.created_s, jobs.finished_s, EXISTS (SELECT 1 FROM results WHERE results.job = jobs.id) "
    "FROM jobs JOIN requests ON jobs.request = requests.id ";

// The current row of a kJobRecordSelect query.
JobRecord job_record(const Statement& query) {
  JobRecord record;
  record.id = query.column_int(0);
  record.kind = query.column_text(1);
  record.state = query.column_text(2);
  record.progress = query.column_double(3);
  record.message = query.column_text(4);
  record.error_json = query.column_text(5);
  record.request_json = query.column_text(6);
  record.created_unix_s = query.column_double(7);
  record.finished_unix_s = query.column_is_null(8) ? 0.0 : query.column_double(8);
  record.has_result = query.column_int(9) != 0;
  return record;
}

}  // namespace

std::optional<JobRecord> JobStore::job(std::int64_t job) {
  std::lock_guard lock(mutex_);
  std::optional<JobRecord> record = job_locked(job);
  if (record && !record->error_json.empty() && !nlohmann::json::accept(record->error_json)) {
    drop_damaged_locked(job, "error");
    record = job_locked(job);
  }
  return record;
}

std::optional<JobRecord> JobStore::job_locked(std::int64_t job) {
  Statement query(db_, std::string(kJobRecordSelect) + "WHERE jobs.id = ?");
  query.bind(1, job);
  if (!query.step()) return std::nullopt;
  return job_record(query);
}

std::optional<std::string> JobStore::result(std::int64_t job) {
  std::lock_guard lock(mutex_);
  Statement query(db_, "SELECT json FROM results WHERE job = ?");
  query.bind(1, job);
  if (!query.step()) return std::nullopt;
  std::string json = query.column_text(0);
  // accept() also rejects strings that are not UTF-8.
  if (nlohmann::json::accept(json)) return json;
  drop_damaged_locked(job, "result");
  return std::nullopt;
}

void JobStore::drop_damaged_locked(std::int64_t job, const std::string& what) {
  const std::string message = "the stored " + what + " of job " + std::to_string(job) +
                              " was damaged (not valid JSON or UTF-8) and is dropped; post the request again to compute it again";
  Transaction transaction(db_);
  Statement drop(db_, "DELETE FROM results WHERE job = ?");
  drop.bind(1, job).step();
  Statement update(db_, "UPDATE jobs SET state = 'failed', message = ?, error = ?, finished_s = coalesce(finished_s, ?) WHERE id = ?");
  update.bind(1, message).bind(2, api::error_json({500, "damaged", message, ""}).dump()).bind(3, unix_now_s()).bind(4, job).step();
  transaction.commit();
  warn(quoted(file_) + ": " + message);
}

std::vector<JobRecord> JobStore::recent_jobs(std::int64_t offset, int limit) {
  std::lock_guard lock(mutex_);
  Statement query(db_, std::string(kJobRecordSelect) + "ORDER BY jobs.id DESC LIMIT ? OFFSET ?");
  query.bind(1, static_cast<std::int64_t>(limit)).bind(2, offset);
  std::vector<JobRecord> records;
  while (query.step()) records.push_back(job_record(query));
  return records;
}

}  // namespace nnm::store
