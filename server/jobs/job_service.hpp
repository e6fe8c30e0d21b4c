#pragma once
// Jobs from request to result: deduplication and the result cache by canonical request, the bounded queue, states
// persisted in the store, progress / points / frames streamed through the pacer, cancellation, time limit, shutdown.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "server/jobs/job_messages.hpp"
#include "server/jobs/pacer.hpp"
#include "server/jobs/result_cache.hpp"
#include "server/jobs/worker_pool.hpp"
#include "server/store/job_store.hpp"

namespace nnm::jobs {

struct JobServiceConfig {
  int workers = 2;                                  // engine threads
  std::size_t queue_capacity = 16;                  // waiting jobs beyond which POST answers 429
  std::chrono::milliseconds time_limit{600'000};    // a running job is stopped and failed ("timeout") after this
  std::chrono::seconds retry_after{5};              // the 429 answer's Retry-After
  std::size_t result_cache_bytes = 64u << 20;       // results kept in memory
  std::chrono::milliseconds progress_interval{100}; // at most one progress message per job per interval
};

// What a finished computation hands back.
struct JobOutput {
  std::string result_json;  // exactly what the CLI writes
  nlohmann::json metrics;   // for the "end" message; null when the kind has none
};

class JobService;
struct LiveJob;

// A running job's line to the service; used from its worker thread only.
class JobContext {
 public:
  // True once the job is cancelled, over its time limit or the server is stopping: return (or throw) soon.
  bool stop_requested() const;
  // The same as a flag an engine can poll itself.
  const std::atomic<bool>& stop_flag() const;
  // Stopped by a shutdown (not a cancel or the time limit): what the job returns now is kept as its partial result.
  bool partial_result_kept() const;
  // fraction 0..1 and a line for humans; sent at most every progress_interval.
  void progress(double fraction, const std::string& message);
  // A modes job's newly found generator point (the object that will appear in the result's points).
  void generator_point(int generator, const nlohmann::json& point);
  // A design job's evaluated setup (the object that will appear in the result's samples); new_best when it is the
  // best candidate so far.
  void design_sample(const nlohmann::json& sample, bool new_best);
  // A binary pose frame at simulated time t_s, streamed in real time: at the first frame's wall time + (t_s - its t_s),
  // or when computed if that is later.
  void frame(double t_s, std::string bytes);
  std::int64_t job() const;
  JobContext(JobService& service, std::shared_ptr<LiveJob> job) : service_(service), job_(std::move(job)) {}

 private:
  JobService& service_;
  std::shared_ptr<LiveJob> job_;
};

struct JobSpec {
  std::string kind;
  std::string canonical_json;  // the cache key: two requests with the same canonical JSON have the same result
  std::function<JobOutput(JobContext& context)> run;
};

struct Submission {
  enum class Outcome {
    queued,      // a new job
    existing,    // the same request is already queued or running: that job
    cached,      // the same request was computed before: that job and its result
    queue_full,  // nothing queued; retry after JobServiceConfig::retry_after
    stopping,    // the server is shutting down
  };
  Outcome outcome = Outcome::queued;
  std::int64_t job = 0;
  JobState state = JobState::queued;
  std::shared_ptr<const std::string> result;
};

// What a late WebSocket subscriber of a job that is not streaming gets.
struct JobReplay {
  bool found = false;
  bool final = false;
  std::vector<std::shared_ptr<const std::string>> messages;
};

struct JobCounts {
  std::size_t queued = 0;
  std::size_t running = 0;
  int workers = 0;
};

class JobService {
 public:
  // Marks the store's unfinished jobs interrupted (a previous process died under them).
  JobService(store::JobStore& store, Pacer& pacer, JobServiceConfig config);
  ~JobService();
  JobService(const JobService&) = delete;
  JobService& operator=(const JobService&) = delete;

  Submission submit(JobSpec spec);
  std::optional<JobView> view(std::int64_t job);
  // Cancels a queued or running job at once (its worker stops at the engine's next check); a finished one is left.
  std::optional<JobView> cancel(std::int64_t job);
  // The stored result of a done job, or null.
  std::shared_ptr<const std::string> result(std::int64_t job);
  JobReplay replay(std::int64_t job);
  JobCounts counts();
  const JobServiceConfig& config() const { return config_; }
  // Stops taking jobs; queued ones become interrupted; running ones get `grace` to finish, then are stopped and
  // become interrupted (they run again when asked again). Returns when every worker is idle.
  void shutdown(std::chrono::milliseconds grace);

 private:
  friend class JobContext;
  // A state change to write to the store once mutex_ is released (the store may take a while; workers take mutex_
  // for every frame).
  struct StateWrite {
    std::int64_t job;
    std::string state;
    double progress;
    std::string message;
    std::string error_json;
  };
  // The answer when the server is stopping or the same request is already queued or running.
  std::optional<Submission> refuse_or_join(const std::string& request_key);
  bool queue_full_locked() const;
  void execute(const std::shared_ptr<LiveJob>& job);
  // The job's final state once its computation returned.
  bool stopped_by_shutdown(const LiveJob& job);
  void keep_partial(LiveJob& job, JobOutput& output);
  void finish_locked(LiveJob& job, bool ok, const nlohmann::json& error, const nlohmann::json& metrics, std::vector<StateWrite>& writes);
  // Stops running jobs that are over the time limit (its own thread).
  void watch_deadlines();
  // Sets a final state once (later calls do nothing) and publishes state + end; a job stopped before it was done has
  // its queued frames skipped. Adds the store write unless done (its result is stored). Caller holds mutex_.
  void finalize_locked(LiveJob& job, JobState state, const nlohmann::json& error, const nlohmann::json& metrics,
                       std::vector<StateWrite>& writes);
  // Releases `lock` (on mutex_) and writes, in the order they were decided; a failed write is logged.
  void persist(std::unique_lock<std::mutex>& lock, const std::vector<StateWrite>& writes);
  void publish_locked(const LiveJob& job, StreamEvent::Kind kind, const nlohmann::json& message);
  JobView view_locked(const LiveJob& job) const;

  store::JobStore& store_;
  Pacer& pacer_;
  const JobServiceConfig config_;
  ResultCache results_;
  // One submission at a time: its store lookups and writes happen without mutex_, but not interleaved with another's.
  std::mutex submit_mutex_;
  std::mutex mutex_;
  // State writes reach the store in the order they were decided (a ticket drawn under mutex_), without mutex_ held.
  std::mutex store_mutex_;
  std::condition_variable store_turn_changed_;
  std::uint64_t next_write_ticket_ = 0;  // guarded by mutex_
  std::uint64_t store_turn_ = 0;         // guarded by store_mutex_: the ticket whose writes go next
  std::condition_variable idle_;
  std::map<std::int64_t, std::shared_ptr<LiveJob>> live_;
  std::map<std::string, std::int64_t> live_by_request_;  // kind + canonical -> queued or running job
  std::size_t running_ = 0;
  bool stopping_ = false;
  std::condition_variable watchdog_wake_;
  bool watchdog_stop_ = false;
  std::thread watchdog_;
  WorkerPool pool_;  // last: its threads stop before the rest goes
};

}  // namespace nnm::jobs
