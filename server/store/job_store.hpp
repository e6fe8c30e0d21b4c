#pragma once
// The persistent record of the server: requests (canonical JSON and its hash), jobs and their states, results.
// SQLite in WAL mode under the data directory; every write is committed before the call returns, so a kill -9 loses
// nothing that was reported done. Checked when opened (store_check.hpp); job ids are never reused, even after the
// store's damage (id_high_water.hpp); a stored result that is not valid JSON is never handed out.
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "server/store/id_high_water.hpp"
#include "server/store/sqlite_db.hpp"

namespace nnm::store {

struct JobRecord {
  std::int64_t id = 0;
  std::string kind;           // modes | simulation | comparison
  std::string state;          // queued | running | done | failed | cancelled | interrupted
  double progress = 0.0;      // 0..1
  std::string message;
  std::string error_json;     // the error object, empty when none
  std::string request_json;   // canonical request
  double created_unix_s = 0.0;
  double finished_unix_s = 0.0;  // 0 while unfinished
  bool has_result = false;       // done, or interrupted with what it computed until then
};

class JobStore {
 public:
  // Opens or creates data_dir/nnmlab.sqlite (creating data_dir). A damaged file is moved aside and a fresh store
  // started, a store that lost jobs is reported (both on stderr); throws StoreError when it cannot start safely.
  explicit JobStore(const std::filesystem::path& data_dir);

  // Marks every queued or running job interrupted (the process that ran them is gone); returns how many.
  int interrupt_unfinished();
  // The newest done job of exactly this request, if any.
  std::optional<std::int64_t> find_done(const std::string& kind, const std::string& hash, const std::string& canonical_json);
  // Records the request (once) and a new queued job for it; returns the job id.
  std::int64_t create_job(const std::string& kind, const std::string& hash, const std::string& canonical_json);
  void set_state(std::int64_t job, const std::string& state, double progress, const std::string& message,
                 const std::string& error_json);
  // Stores the result and marks the job done, atomically.
  void finish(std::int64_t job, const std::string& result_json, const std::string& message);
  // Stores what a job stopped by a shutdown computed and marks it interrupted, atomically: never found by find_done.
  void keep_partial(std::int64_t job, const std::string& result_json, double progress, const std::string& message);
  // A job whose stored error is not valid JSON reads failed with code "damaged" (see result()).
  std::optional<JobRecord> job(std::int64_t job);
  // The result, when stored and valid JSON (UTF-8). A damaged one is dropped: the job becomes failed with error code
  // "damaged", so that its request runs again when posted again; reported on stderr once.
  std::optional<std::string> result(std::int64_t job);
  // Up to `limit` jobs, newest first, skipping the `offset` newest (the history listing; an indexed, bounded query).
  std::vector<JobRecord> recent_jobs(std::int64_t offset, int limit);

 private:
  // The result and the job's final state, atomically.
  void store_result(std::int64_t job, const std::string& result_json, const char* state, double progress,
                    const std::string& message);
  std::optional<JobRecord> job_locked(std::int64_t job);
  void drop_damaged_locked(std::int64_t job, const std::string& what);

  std::mutex mutex_;
  std::filesystem::path file_;
  IdHighWater high_water_;
  std::int64_t next_job_id_;
  Database db_;
};

}  // namespace nnm::store
