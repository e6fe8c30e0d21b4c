#include "server/store/job_store.hpp"

#include <chrono>

namespace nnm::store {
namespace {

double unix_now_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::filesystem::path database_path(const std::filesystem::path& data_dir) {
  std::filesystem::create_directories(data_dir);
  return data_dir / "nnmlab.sqlite";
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

JobStore::JobStore(const std::filesystem::path& data_dir) : db_(database_path(data_dir)) {
  db_.exec("PRAGMA journal_mode = WAL");
  // WAL + NORMAL: a commit survives the process being killed (not a power cut, which may lose the last ones).
  db_.exec("PRAGMA synchronous = NORMAL");
  db_.exec("PRAGMA foreign_keys = ON");
  db_.exec(kSchema);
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
  Statement insert_job(db_, "INSERT INTO jobs (request, state, created_s) VALUES (?, 'queued', ?)");
  insert_job.bind(1, request).bind(2, unix_now_s()).step();
  const std::int64_t job = db_.last_insert_id();
  transaction.commit();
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
  std::lock_guard lock(mutex_);
  Transaction transaction(db_);
  Statement insert(db_, "INSERT OR REPLACE INTO results (job, json) VALUES (?, ?)");
  insert.bind(1, job).bind(2, result_json).step();
  Statement update(db_, "UPDATE jobs SET state = 'done', progress = 1, message = ?, error = NULL, finished_s = ? WHERE id = ?");
  update.bind(1, message).bind(2, unix_now_s()).bind(3, job).step();
  transaction.commit();
}

namespace {

constexpr const char* kJobRecordSelect =
    "SELECT jobs.id, requests.kind, jobs.state, jobs.progress, jobs.message, jobs.error, requests.canonical, "
    "jobs.created_s, jobs.finished_s FROM jobs JOIN requests ON jobs.request = requests.id ";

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
  return record;
}

}  // namespace

std::optional<JobRecord> JobStore::job(std::int64_t job) {
  std::lock_guard lock(mutex_);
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
  return query.column_text(0);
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
