#include "server/jobs/job_service.hpp"

#include <iostream>

#include "engine/common/errors.hpp"
#include "server/api/errors_json.hpp"
#include "server/store/content_hash.hpp"

namespace nnm::jobs {

using Clock = std::chrono::steady_clock;

// A job while this process knows it; fields below `run` are guarded by JobService::mutex_.
struct LiveJob {
  std::int64_t id = 0;
  std::string kind;
  std::string request_key;
  std::function<JobOutput(JobContext&)> run;
  JobState state = JobState::queued;
  double progress = 0.0;
  std::string message;
  nlohmann::json error;
  Clock::time_point started{};
  Clock::time_point deadline = Clock::time_point::max();
  Clock::time_point last_progress_event{};
  struct FrameClock {
    Clock::time_point wall;
    double t_s;
  };
  std::optional<FrameClock> first_frame;  // when the first pose frame was computed, and its simulated time
  std::atomic<bool> stop{false};       // cancel, shutdown, time limit: read by the worker without the lock
  std::atomic<bool> timed_out{false};  // set with `stop` by the deadline watchdog
  bool has_result = false;             // done, or stopped by a shutdown with its partial result stored
};

namespace {

constexpr const char* kInterrupted = "the server stopped before this job finished";
constexpr const char* kInterruptedWithResult =
    "the server stopped before this job finished: its result holds what it computed";

std::shared_ptr<const std::string> shared_text(const nlohmann::json& message) {
  return std::make_shared<const std::string>(message.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}

nlohmann::json error_object(const api::ApiError& error) { return api::error_json(error); }

}  // namespace

bool JobContext::stop_requested() const { return job_->stop.load(); }

const std::atomic<bool>& JobContext::stop_flag() const { return job_->stop; }

bool JobContext::partial_result_kept() const { return job_->stop.load() && service_.stopped_by_shutdown(*job_); }

std::int64_t JobContext::job() const { return job_->id; }

void JobContext::progress(double fraction, const std::string& message) {
  std::lock_guard lock(service_.mutex_);
  if (is_final(job_->state)) return;
  job_->progress = fraction < 0.0 ? 0.0 : (fraction > 1.0 ? 1.0 : fraction);
  job_->message = message;
  const Clock::time_point now = Clock::now();
  if (now - job_->last_progress_event < service_.config_.progress_interval) return;
  job_->last_progress_event = now;
  StreamEvent event{StreamEvent::Kind::progress, job_->id, shared_text(progress_message(job_->id, job_->progress, message)),
                    shared_text(state_message(service_.view_locked(*job_))), 0.0};
  service_.pacer_.schedule_now(std::move(event));
}

void JobContext::generator_point(int generator, const nlohmann::json& point) {
  std::lock_guard lock(service_.mutex_);
  if (is_final(job_->state)) return;
  service_.publish_locked(*job_, StreamEvent::Kind::point, point_message(job_->id, generator, point));
}

void JobContext::design_sample(const nlohmann::json& sample, bool new_best) {
  std::lock_guard lock(service_.mutex_);
  if (is_final(job_->state)) return;
  service_.publish_locked(*job_, StreamEvent::Kind::point, design_sample_message(job_->id, sample, new_best));
}

void JobContext::frame(double t_s, std::string bytes) {
  std::lock_guard lock(service_.mutex_);
  if (is_final(job_->state)) return;
  // Real-time pace from the first frame on (a job may spend a while setting up before its first frame).
  if (!job_->first_frame) job_->first_frame = {Clock::now(), t_s};
  const auto due = job_->first_frame->wall +
                   std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(t_s - job_->first_frame->t_s));
  service_.pacer_.schedule({StreamEvent::Kind::frame, job_->id, std::make_shared<const std::string>(std::move(bytes)), nullptr, t_s},
                           due);
}

JobService::JobService(store::JobStore& store, Pacer& pacer, JobServiceConfig config)
    : store_(store), pacer_(pacer), config_(config), results_(config.result_cache_bytes),
      watchdog_([this] { watch_deadlines(); }), pool_(config.workers) {
  store_.interrupt_unfinished();
}

JobService::~JobService() {
  shutdown(std::chrono::milliseconds(0));
  {
    std::lock_guard lock(mutex_);
    watchdog_stop_ = true;
  }
  watchdog_wake_.notify_all();
  watchdog_.join();
}

void JobService::watch_deadlines() {
  // Checked this often: the time limit is kept to within this (plus the engine's polling interval).
  constexpr auto kInterval = std::chrono::milliseconds(20);
  std::unique_lock lock(mutex_);
  while (!watchdog_stop_) {
    watchdog_wake_.wait_for(lock, kInterval);
    const Clock::time_point now = Clock::now();
    for (auto& [id, job] : live_)
      if (job->state == JobState::running && now >= job->deadline && !job->stop.load()) {
        job->timed_out = true;
        job->stop = true;
      }
  }
}

JobView JobService::view_locked(const LiveJob& job) const {
  return {job.id, job.kind, job.state, job.progress, job.message, job.error, job.has_result};
}

void JobService::publish_locked(const LiveJob& job, StreamEvent::Kind kind, const nlohmann::json& message) {
  pacer_.schedule_now({kind, job.id, shared_text(message), nullptr, 0.0});
}

std::optional<Submission> JobService::refuse_or_join(const std::string& request_key) {
  std::lock_guard lock(mutex_);
  if (stopping_) return Submission{Submission::Outcome::stopping, 0, JobState::queued, nullptr};
  if (const auto found = live_by_request_.find(request_key); found != live_by_request_.end())
    return Submission{Submission::Outcome::existing, found->second, live_.at(found->second)->state, nullptr};
  return std::nullopt;
}

bool JobService::queue_full_locked() const {
  // Room: an idle worker, or a free place among the queue_capacity that may wait.
  std::size_t waiting = 0;
  for (const auto& [id, live] : live_) waiting += live->state == JobState::queued;
  return waiting + running_ >= static_cast<std::size_t>(pool_.workers()) + config_.queue_capacity;
}

Submission JobService::submit(JobSpec spec) {
  const std::string request_key = spec.kind + "\n" + spec.canonical_json;
  const std::string hash = store::content_hash(request_key);
  std::lock_guard submitting(submit_mutex_);
  if (std::optional<Submission> answered = refuse_or_join(request_key)) return *answered;
  if (const std::optional<std::int64_t> done = store_.find_done(spec.kind, hash, spec.canonical_json)) {
    std::shared_ptr<const std::string> cached = result(*done);
    if (cached) return {Submission::Outcome::cached, *done, JobState::done, cached};
  }
  {
    // Only this submission adds jobs meanwhile: room now is room at the insertion below.
    std::lock_guard lock(mutex_);
    if (queue_full_locked()) return {Submission::Outcome::queue_full, 0, JobState::queued, nullptr};
  }
  auto job = std::make_shared<LiveJob>();
  job->id = store_.create_job(spec.kind, hash, spec.canonical_json);
  job->kind = spec.kind;
  job->request_key = request_key;
  job->run = std::move(spec.run);
  job->message = "queued";
  std::unique_lock lock(mutex_);
  if (stopping_) {
    persist(lock, {{job->id, to_string(JobState::interrupted), 0.0, "the server stopped before this job started", ""}});
    return {Submission::Outcome::stopping, 0, JobState::queued, nullptr};
  }
  live_[job->id] = job;
  live_by_request_[request_key] = job->id;
  publish_locked(*job, StreamEvent::Kind::state, state_message(view_locked(*job)));
  // The pool stops only in shutdown(), after stopping_ is set under mutex_: this cannot fail.
  pool_.submit([this, job] { execute(job); });
  return {Submission::Outcome::queued, job->id, JobState::queued, nullptr};
}

std::optional<JobView> JobService::view(std::int64_t job) {
  {
    std::lock_guard lock(mutex_);
    if (const auto found = live_.find(job); found != live_.end()) return view_locked(*found->second);
  }
  const std::optional<store::JobRecord> record = store_.job(job);
  if (!record) return std::nullopt;
  JobView view{record->id, record->kind, job_state_from_string(record->state).value_or(JobState::failed), record->progress,
               record->message, nullptr, record->has_result};
  if (!record->error_json.empty()) view.error = nlohmann::json::parse(record->error_json, nullptr, false);
  return view;
}

std::optional<JobView> JobService::cancel(std::int64_t job) {
  std::unique_lock lock(mutex_);
  const auto found = live_.find(job);
  if (found == live_.end()) {
    lock.unlock();
    return view(job);
  }
  LiveJob& live = *found->second;
  std::vector<StateWrite> writes;
  if (!is_final(live.state)) {
    live.stop = true;
    finalize_locked(live, JobState::cancelled, nullptr, nullptr, writes);
  }
  const JobView answer = view_locked(live);
  persist(lock, writes);
  return answer;
}

std::shared_ptr<const std::string> JobService::result(std::int64_t job) {
  if (std::shared_ptr<const std::string> cached = results_.find(job)) return cached;
  std::optional<std::string> stored = store_.result(job);
  if (!stored) return nullptr;
  auto shared = std::make_shared<const std::string>(std::move(*stored));
  results_.insert(job, shared);
  return shared;
}

JobReplay JobService::replay(std::int64_t job) {
  const std::optional<JobView> found = view(job);
  if (!found) return {};
  JobReplay replay{true, is_final(found->state), {shared_text(state_message(*found))}};
  if (replay.final) replay.messages.push_back(shared_text(end_message(*found, nullptr)));
  return replay;
}

JobCounts JobService::counts() {
  std::lock_guard lock(mutex_);
  JobCounts counts{0, running_, pool_.workers()};
  for (const auto& [id, job] : live_)
    if (job->state == JobState::queued) ++counts.queued;
  return counts;
}

void JobService::finalize_locked(LiveJob& job, JobState state, const nlohmann::json& error, const nlohmann::json& metrics,
                                 std::vector<StateWrite>& writes) {
  if (is_final(job.state)) return;
  job.state = state;
  job.error = error;
  if (state == JobState::done) job.progress = 1.0;
  live_by_request_.erase(job.request_key);
  switch (state) {
    case JobState::done: job.message = "done"; break;
    case JobState::cancelled: job.message = "cancelled"; break;
    case JobState::interrupted:
      job.message = job.has_result ? kInterruptedWithResult : kInterrupted;
      break;
    default: job.message = error.is_object() ? error.value("message", std::string("failed")) : std::string("failed"); break;
  }
  // A stream that stops early ends now, not after the frames computed before the stop have played.
  if (state != JobState::done) pacer_.skip_queued_frames(job.id);
  const JobView view = view_locked(job);
  publish_locked(job, StreamEvent::Kind::state, state_message(view));
  publish_locked(job, StreamEvent::Kind::end, end_message(view, metrics));
  if (state != JobState::done) writes.push_back({job.id, to_string(state), job.progress, job.message, error.is_null() ? "" : error.dump()});
}

void JobService::persist(std::unique_lock<std::mutex>& lock, const std::vector<StateWrite>& writes) {
  const std::uint64_t ticket = next_write_ticket_++;
  lock.unlock();
  std::unique_lock store_lock(store_mutex_);
  store_turn_changed_.wait(store_lock, [&] { return store_turn_ == ticket; });
  for (const StateWrite& write : writes) {
    try {
      store_.set_state(write.job, write.state, write.progress, write.message, write.error_json);
    } catch (const std::exception& e) {
      // This process still knows the state; a restart marks the job interrupted.
      std::cerr << "nnm serve: error: cannot store the state of job " << write.job << ": " << e.what() << std::endl;
    }
  }
  ++store_turn_;
  store_lock.unlock();
  store_turn_changed_.notify_all();
}

void JobService::execute(const std::shared_ptr<LiveJob>& job) {
  {
    std::unique_lock lock(mutex_);
    if (is_final(job->state)) {
      // Cancelled while queued: gone from live_ once the store has that (every write decided so far is stored).
      std::unique_lock store_lock(store_mutex_);
      store_turn_changed_.wait(store_lock, [&] { return store_turn_ == next_write_ticket_; });
      live_.erase(job->id);
      return;
    }
    job->state = JobState::running;
    job->message = "running";
    ++running_;
    publish_locked(*job, StreamEvent::Kind::state, state_message(view_locked(*job)));
    // The clock of the time limit and of streamed frames starts as the computation does.
    job->started = Clock::now();
    job->deadline = job->started + config_.time_limit;
    persist(lock, {{job->id, to_string(JobState::running), 0.0, job->message, ""}});
  }
  JobContext context(*this, job);
  JobOutput output;
  nlohmann::json error;
  try {
    output = job->run(context);
  } catch (const InputError& e) {
    error = error_object({422, "invalid", e.message(), e.field()});
  } catch (const std::exception& e) {
    error = error_object({500, "internal", e.what(), ""});
  }
  const bool ok = error.is_null() && !job->stop.load();
  std::shared_ptr<const std::string> result;
  if (error.is_null() && !ok && !output.result_json.empty() && stopped_by_shutdown(*job)) keep_partial(*job, output);
  if (ok) {
    result = std::make_shared<const std::string>(std::move(output.result_json));
    try {
      store_.finish(job->id, *result, "done");
    } catch (const std::exception& e) {
      error = error_object({500, "internal", std::string("cannot store the result: ") + e.what(), ""});
    }
  }
  {
    std::unique_lock lock(mutex_);
    if (error.is_null() && ok) {
      job->has_result = true;
      results_.insert(job->id, result);
    }
    std::vector<StateWrite> writes;
    finish_locked(*job, error.is_null() && ok, error, output.metrics, writes);
    persist(lock, writes);
  }
  // Gone from live_ once the store has its final state, so view() never reads an older one.
  std::lock_guard lock(mutex_);
  --running_;
  live_.erase(job->id);
  idle_.notify_all();
}

bool JobService::stopped_by_shutdown(const LiveJob& job) {
  std::lock_guard lock(mutex_);
  return stopping_ && !job.timed_out.load() && !is_final(job.state);  // not a cancel (final) nor the time limit
}

// What a job stopped by a shutdown computed until then (the runners return it as for a cancel) is kept: nothing a
// user computed is lost to a restart. Its request still runs again when posted again (find_done takes done jobs only).
void JobService::keep_partial(LiveJob& job, JobOutput& output) {
  double progress = 0.0;
  {
    std::lock_guard lock(mutex_);
    progress = job.progress;
  }
  try {
    store_.keep_partial(job.id, output.result_json, progress, kInterruptedWithResult);
  } catch (const std::exception& e) {
    std::cerr << "nnm serve: error: cannot store the partial result of job " << job.id << ": " << e.what() << std::endl;
    return;
  }
  std::lock_guard lock(mutex_);
  job.has_result = true;
  results_.insert(job.id, std::make_shared<const std::string>(std::move(output.result_json)));
}

void JobService::finish_locked(LiveJob& job, bool ok, const nlohmann::json& error, const nlohmann::json& metrics,
                               std::vector<StateWrite>& writes) {
  if (ok) return finalize_locked(job, JobState::done, nullptr, metrics, writes);
  if (job.timed_out.load()) {
    const double limit_s = std::chrono::duration<double>(config_.time_limit).count();
    const nlohmann::json timeout = error_object({422, "timeout", "over the time limit of " + std::to_string(limit_s) + " s", ""});
    return finalize_locked(job, JobState::failed, timeout, nullptr, writes);
  }
  if (job.stop.load()) return finalize_locked(job, JobState::interrupted, nullptr, nullptr, writes);  // a no-op after a cancel
  finalize_locked(job, JobState::failed, error, nullptr, writes);
}

void JobService::shutdown(std::chrono::milliseconds grace) {
  std::unique_lock lock(mutex_);
  if (!stopping_) {
    stopping_ = true;
    std::vector<StateWrite> writes;
    for (auto& [id, job] : live_)
      if (job->state == JobState::queued) {
        job->stop = true;
        finalize_locked(*job, JobState::interrupted, nullptr, nullptr, writes);
      }
    persist(lock, writes);
    lock.lock();
  }
  idle_.wait_for(lock, grace, [this] { return running_ == 0; });
  for (auto& [id, job] : live_) job->stop = true;
  lock.unlock();
  pool_.shutdown();
}

}  // namespace nnm::jobs
