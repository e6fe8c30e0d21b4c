#pragma once
// Delivers stream events at their due wall time on one thread, in order per job, so a simulation computed faster than
// real time still streams at real-time pace without holding a worker. Bounded: past the bound, the job with the most
// queued pose frames keeps only every other one of them and of those it computes next (evenly thinned, its latest frame
// always kept); states, points and ends are never dropped.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <thread>

#include "server/jobs/stream_event.hpp"

namespace nnm::jobs {

class Pacer {
 public:
  using Clock = std::chrono::steady_clock;
  // max_queued_frames: pose frames waiting (all jobs) beyond which the job with the most is thinned.
  explicit Pacer(EventSink sink, std::size_t max_queued_frames = 16384);
  ~Pacer();
  Pacer(const Pacer&) = delete;
  Pacer& operator=(const Pacer&) = delete;
  // Delivers the event at `due`, or after the job's earlier events if they are due later. Thread-safe.
  void schedule(StreamEvent event, Clock::time_point due);
  // Delivers it as soon as the job's earlier events are out.
  void schedule_now(StreamEvent event) { schedule(std::move(event), Clock::now()); }
  // Drops the job's queued pose frames and makes its other queued events due now: a stream that stopped early ends
  // without first playing what was computed before the stop. Thread-safe.
  void skip_queued_frames(std::int64_t job);
  // Pose frames dropped so far: thinned past the bound, or overdue with a later overdue frame of the job behind them.
  std::uint64_t dropped_frames();

 private:
  struct Entry {
    Clock::time_point due;
    std::uint64_t sequence;
    StreamEvent event;
    std::uint64_t frame_number = 0;  // a frame's place among the job's frames
    bool provisional = false;        // a frame off the stride, queued only while it is the job's latest
  };
  struct JobQueue {
    std::deque<Entry> entries;  // by due: a job's dues never decrease
    std::size_t frames = 0;
    std::uint64_t frames_scheduled = 0;
    std::uint64_t stride = 1;  // frames kept: every stride-th by frame_number, and the latest
  };
  void loop();
  using Queues = std::map<std::int64_t, JobQueue>;
  // The job whose next event is due first; end() when nothing waits. Caller holds mutex_.
  Queues::iterator next_locked();
  // Pops the job's next event to deliver, skipping overdue frames that a later overdue frame replaces.
  StreamEvent pop_locked(Queues::iterator queue, Clock::time_point now);
  void drop_frame_locked(JobQueue& queue);
  void thin_locked();

  EventSink sink_;
  const std::size_t max_queued_frames_;
  std::mutex mutex_;
  std::condition_variable wake_;
  Queues queues_;
  std::size_t queued_frames_ = 0;
  std::uint64_t dropped_frames_ = 0;
  std::uint64_t next_sequence_ = 0;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace nnm::jobs
