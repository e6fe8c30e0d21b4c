// The job service with stand-in computations: deduplication, the result cache, the bounded queue, cancellation that
// frees the worker and ends the stream at once, the time limit, failures naming the field, shutdown, the order and pace
// of stream events, and the pacer's bound.
#include <gtest/gtest.h>

#include <algorithm>
#include <future>
#include <thread>

#include "engine/common/errors.hpp"
#include "server/jobs/job_service.hpp"
#include "tests/server/support/server_process.hpp"

namespace nnm::jobs {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

struct Recorded {
  StreamEvent event;
  Clock::time_point at;
};

// Collects what the pacer delivers.
struct Recorder {
  std::mutex mutex;
  std::vector<Recorded> events;
  EventSink sink() {
    return [this](const StreamEvent& event) {
      std::lock_guard lock(mutex);
      events.push_back({event, Clock::now()});
    };
  }
  std::vector<Recorded> of_job(std::int64_t job) {
    std::lock_guard lock(mutex);
    std::vector<Recorded> out;
    for (const Recorded& r : events)
      if (r.event.job == job) out.push_back(r);
    return out;
  }
};

struct Fixture {
  explicit Fixture(const std::string& name, JobServiceConfig config = {})
      : store(test::scratch_dir(name)), pacer(recorder.sink()), service(store, pacer, config) {}
  Recorder recorder;
  store::JobStore store;
  Pacer pacer;
  JobService service;
};

JobSpec spec(const std::string& canonical, std::function<JobOutput(JobContext&)> run) { return {"modes", canonical, std::move(run)}; }

JobOutput answer(const std::string& text) { return {text, {{"points", 1}}}; }

// Runs until asked to stop, polling every millisecond like the engine between steps.
JobOutput spin(JobContext& context) {
  while (!context.stop_requested()) std::this_thread::sleep_for(1ms);
  return answer("{}");
}

// The job's events once its end has been delivered (the pacer delivers on its own thread).
std::vector<Recorded> events_until_end(Recorder& recorder, std::int64_t job) {
  const auto deadline = Clock::now() + 5s;
  while (Clock::now() < deadline) {
    const std::vector<Recorded> events = recorder.of_job(job);
    if (!events.empty() && events.back().event.kind == StreamEvent::Kind::end) return events;
    std::this_thread::sleep_for(2ms);
  }
  return recorder.of_job(job);
}

bool wait_for_state(JobService& service, std::int64_t job, JobState state, std::chrono::milliseconds timeout = 10s) {
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    if (service.view(job)->state == state) return true;
    std::this_thread::sleep_for(1ms);
  }
  return false;
}

// The service decides a state under its lock and writes it to the store just after: the store catches up.
bool wait_for_stored_state(store::JobStore& store, std::int64_t job, const std::string& state,
                           std::chrono::milliseconds timeout = 10s) {
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    if (store.job(job)->state == state) return true;
    std::this_thread::sleep_for(1ms);
  }
  return false;
}

TEST(JobService, SameRequestIsOneJobThenACacheHit) {
  Fixture f("jobs_cache");
  std::atomic<bool> release{false};
  std::atomic<int> runs{0};
  auto run = [&](JobContext&) {
    ++runs;
    while (!release) std::this_thread::sleep_for(1ms);
    return answer(R"({"result":1})");
  };
  const Submission first = f.service.submit(spec("{\"a\":1}", run));
  const Submission again = f.service.submit(spec("{\"a\":1}", run));
  EXPECT_EQ(first.outcome, Submission::Outcome::queued);
  EXPECT_EQ(again.outcome, Submission::Outcome::existing);
  EXPECT_EQ(again.job, first.job);
  release = true;
  ASSERT_TRUE(wait_for_state(f.service, first.job, JobState::done));
  const Submission cached = f.service.submit(spec("{\"a\":1}", run));
  EXPECT_EQ(cached.outcome, Submission::Outcome::cached);
  EXPECT_EQ(cached.job, first.job);
  EXPECT_EQ(*cached.result, R"({"result":1})");
  EXPECT_EQ(runs, 1);
  EXPECT_EQ(f.service.submit(spec("{\"a\":2}", run)).outcome, Submission::Outcome::queued);  // another request
}

TEST(JobService, FullQueueRefusesAndCancelFreesTheWorkerAtOnce) {
  JobServiceConfig config;
  config.workers = 1;
  config.queue_capacity = 1;
  Fixture f("jobs_queue", config);
  const Submission running = f.service.submit(spec("1", spin));
  ASSERT_TRUE(wait_for_state(f.service, running.job, JobState::running));
  std::atomic<bool> second_started{false};
  const Submission waiting = f.service.submit(spec("2", [&](JobContext&) {
    second_started = true;
    return answer("{}");
  }));
  EXPECT_EQ(waiting.outcome, Submission::Outcome::queued);
  EXPECT_EQ(f.service.submit(spec("3", spin)).outcome, Submission::Outcome::queue_full);
  EXPECT_EQ(f.service.counts().queued, 1u);
  EXPECT_EQ(f.service.counts().running, 1u);

  EXPECT_EQ(f.service.cancel(running.job)->state, JobState::cancelled);  // answered at once
  // The spinning job never ends by itself: the next job can only start because the cancel freed its worker.
  ASSERT_TRUE(wait_for_state(f.service, waiting.job, JobState::done));
  ASSERT_TRUE(second_started);
  EXPECT_TRUE(wait_for_stored_state(f.store, running.job, "cancelled"));
  EXPECT_FALSE(f.service.result(running.job));
  const std::vector<Recorded> events = events_until_end(f.recorder, running.job);
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().event.kind, StreamEvent::Kind::end);
  EXPECT_EQ(nlohmann::json::parse(*events.back().event.payload)["state"], "cancelled");
}

TEST(JobService, TimeLimitFailsTheJob) {
  JobServiceConfig config;
  config.time_limit = 150ms;
  Fixture f("jobs_timeout", config);
  const Clock::time_point start = Clock::now();
  const Submission job = f.service.submit(spec("slow", spin));
  ASSERT_TRUE(wait_for_state(f.service, job.job, JobState::failed));
  EXPECT_GE(Clock::now() - start, 150ms);
  const JobView view = *f.service.view(job.job);
  EXPECT_EQ(view.error["code"], "timeout");
  ASSERT_TRUE(wait_for_stored_state(f.store, job.job, "failed"));
  EXPECT_EQ(nlohmann::json::parse(f.store.job(job.job)->error_json)["code"], "timeout");
}

TEST(JobService, InputErrorFailsTheJobNamingTheField) {
  Fixture f("jobs_input_error");
  const Submission job = f.service.submit(spec("bad", [](JobContext&) -> JobOutput {
    throw InputError("q_eq_deg", "not a strict minimum of the potential");
  }));
  ASSERT_TRUE(wait_for_state(f.service, job.job, JobState::failed));
  const JobView view = *f.service.view(job.job);
  EXPECT_EQ(view.error["code"], "invalid");
  EXPECT_EQ(view.error["field"], "q_eq_deg");
  // A failed request is not a cached one: posting it again runs it again.
  EXPECT_EQ(f.service.submit(spec("bad", spin)).outcome, Submission::Outcome::queued);
}

TEST(JobService, ShutdownInterruptsRunningAndQueuedJobs) {
  JobServiceConfig config;
  config.workers = 1;
  Fixture f("jobs_shutdown", config);
  const Submission running = f.service.submit(spec("r", spin));
  ASSERT_TRUE(wait_for_state(f.service, running.job, JobState::running));
  const Submission queued = f.service.submit(spec("q", spin));
  f.service.shutdown(50ms);
  EXPECT_EQ(f.store.job(running.job)->state, "interrupted");
  EXPECT_EQ(f.store.job(queued.job)->state, "interrupted");
  EXPECT_EQ(f.service.submit(spec("new", spin)).outcome, Submission::Outcome::stopping);
}

TEST(JobService, StreamsInOrderWithFramesAtSimulatedTime) {
  Fixture f("jobs_stream");
  Clock::time_point first_frame{};
  const Submission job = f.service.submit(spec("stream", [&](JobContext& context) {
    context.generator_point(1, {{"energy", 0.1}});
    std::this_thread::sleep_for(50ms);  // setting up: the stream's clock starts at the first frame, not here
    first_frame = Clock::now();
    for (int i = 0; i <= 10; ++i) context.frame(0.5 + 0.03 * i, "frame" + std::to_string(i));
    context.generator_point(2, {{"energy", 0.2}});
    return answer(R"({"done":true})");
  }));
  ASSERT_TRUE(wait_for_state(f.service, job.job, JobState::done));
  const std::vector<Recorded> events = events_until_end(f.recorder, job.job);
  std::vector<std::string> kinds;
  for (const Recorded& r : events) {
    switch (r.event.kind) {
      case StreamEvent::Kind::state: kinds.push_back(nlohmann::json::parse(*r.event.payload)["state"]); break;
      case StreamEvent::Kind::point: kinds.push_back("point"); break;
      case StreamEvent::Kind::frame: kinds.push_back(*r.event.payload); break;
      case StreamEvent::Kind::end: kinds.push_back("end"); break;
      case StreamEvent::Kind::progress: kinds.push_back("progress"); break;
    }
  }
  std::vector<std::string> expected = {"queued", "running", "point"};
  for (int i = 0; i <= 10; ++i) expected.push_back("frame" + std::to_string(i));
  // The second point was found right after the frames were computed, but it follows them: one ordered timeline.
  for (const char* tail : {"point", "done", "end"}) expected.push_back(tail);
  EXPECT_EQ(kinds, expected);
  // Frame i (simulated 0.5 + 0.03 i s) is due 0.03 i s after the first frame was computed: delivered no earlier (the
  // pacer's clock; how much later depends on the machine's load).
  for (const Recorded& r : events) {
    if (r.event.kind != StreamEvent::Kind::frame) continue;
    const auto due = first_frame + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(r.event.t_s - 0.5));
    EXPECT_GE(r.at, due - 1ms) << *r.event.payload;
  }
}

TEST(JobService, ACancelledJobsEndOvertakesItsQueuedFrames) {
  Fixture f("jobs_cancel_overtakes");
  std::atomic<bool> computed{false};
  constexpr int kFrames = 600;
  const Submission job = f.service.submit(spec("long stream", [&](JobContext& context) {
    // 60 s of stream computed at once, then the job keeps running.
    for (int i = 0; i < kFrames; ++i) context.frame(0.1 * i, "frame");
    computed = true;
    return spin(context);
  }));
  while (!computed) std::this_thread::sleep_for(1ms);
  EXPECT_EQ(f.service.cancel(job.job)->state, JobState::cancelled);
  // Within events_until_end's 5 s, not after the 60 s the queued frames would have played.
  const std::vector<Recorded> events = events_until_end(f.recorder, job.job);
  ASSERT_FALSE(events.empty());
  ASSERT_EQ(events.back().event.kind, StreamEvent::Kind::end);
  EXPECT_EQ(nlohmann::json::parse(*events.back().event.payload)["state"], "cancelled");
  const auto frames = std::count_if(events.begin(), events.end(), [](const Recorded& r) { return r.event.kind == StreamEvent::Kind::frame; });
  EXPECT_LT(frames, kFrames);
}

// A sink held on its first event until the test opens it: what is scheduled meanwhile is all queued at once.
struct GatedRecorder : Recorder {
  std::promise<void> open;
  std::shared_future<void> opened = open.get_future().share();
  EventSink gated_sink() {
    return [this, inner = sink()](const StreamEvent& event) {
      opened.wait();
      inner(event);
    };
  }
};

std::shared_ptr<const std::string> text(const std::string& s) { return std::make_shared<const std::string>(s); }

std::vector<std::string> payloads(const std::vector<Recorded>& events) {
  std::vector<std::string> out;
  for (const Recorded& r : events) out.push_back(*r.event.payload);
  return out;
}

TEST(Pacer, PastItsBoundQueuedFramesAreThinnedEvenlyKeepingTheLatestAndEveryOtherEvent) {
  GatedRecorder recorder;
  constexpr std::size_t kBound = 100;
  Pacer pacer(recorder.gated_sink(), kBound);
  pacer.schedule_now({StreamEvent::Kind::state, 1, text("running"), nullptr, 0.0});
  // Due from 1 s on, 1 ms apart: queued (the sink is held), not overdue, when the bound is passed.
  const Clock::time_point start = Clock::now() + 1s;
  constexpr int kFrames = 1000;
  for (int i = 0; i < kFrames; ++i) {
    pacer.schedule({StreamEvent::Kind::frame, 1, text(std::to_string(i)), nullptr, 0.001 * i}, start + i * 1ms);
    if (i == kFrames / 2) pacer.schedule_now({StreamEvent::Kind::point, 1, text("point"), nullptr, 0.0});
  }
  pacer.schedule_now({StreamEvent::Kind::end, 1, text("end"), nullptr, 0.0});
  recorder.open.set_value();
  const std::vector<std::string> delivered = payloads(events_until_end(recorder, 1));
  ASSERT_GE(delivered.size(), 4u);
  EXPECT_EQ(delivered.front(), "running");
  EXPECT_EQ(delivered.back(), "end");
  EXPECT_EQ(delivered[delivered.size() - 2], std::to_string(kFrames - 1));  // the latest frame is never dropped
  EXPECT_EQ(std::count(delivered.begin(), delivered.end(), "point"), 1);
  std::vector<int> frames;
  for (const std::string& p : delivered)
    if (p != "running" && p != "point" && p != "end") frames.push_back(std::stoi(p));
  EXPECT_LE(frames.size(), kBound);
  EXPECT_TRUE(std::is_sorted(frames.begin(), frames.end()));
  EXPECT_EQ(pacer.dropped_frames(), static_cast<std::uint64_t>(kFrames) - frames.size());
  // Thinned evenly: no gap between kept frames, nor before the first, wider than a tenth of the stream. (Not frame 0
  // itself: delivered more than 1 ms late, as on a loaded machine, it is an overdue frame with a newer one behind it,
  // which the pacer rightly drops; a clean clone's run kept 32 first.)
  ASSERT_GE(frames.size(), 10u);
  EXPECT_LT(frames.front(), kFrames / 10);
  for (std::size_t i = 1; i < frames.size(); ++i) EXPECT_LT(frames[i] - frames[i - 1], kFrames / 10) << "frame " << frames[i];
}

TEST(Pacer, ASlowSinkGetsOnlyTheLatestOfAJobsOverdueFrames) {
  GatedRecorder recorder;
  Pacer pacer(recorder.gated_sink());
  pacer.schedule_now({StreamEvent::Kind::state, 1, text("running"), nullptr, 0.0});
  for (int i = 0; i < 10; ++i) pacer.schedule_now({StreamEvent::Kind::frame, 1, text(std::to_string(i)), nullptr, 0.01 * i});
  pacer.schedule_now({StreamEvent::Kind::point, 1, text("point"), nullptr, 0.0});
  pacer.schedule_now({StreamEvent::Kind::end, 1, text("end"), nullptr, 0.0});
  recorder.open.set_value();
  EXPECT_EQ(payloads(events_until_end(recorder, 1)), (std::vector<std::string>{"running", "9", "point", "end"}));
  EXPECT_EQ(pacer.dropped_frames(), 9u);
}

}  // namespace
}  // namespace nnm::jobs
