#pragma once
// Delivers stream events at their due wall time on one thread, in order per job, so a simulation computed faster than
// real time still streams at real-time pace without holding a worker.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>
#include <queue>
#include <thread>
#include <vector>

#include "server/jobs/stream_event.hpp"

namespace nnm::jobs {

class Pacer {
 public:
  using Clock = std::chrono::steady_clock;
  explicit Pacer(EventSink sink);
  ~Pacer();
  Pacer(const Pacer&) = delete;
  Pacer& operator=(const Pacer&) = delete;
  // Delivers the event at `due`, or after the job's earlier events if they are due later. Thread-safe.
  void schedule(StreamEvent event, Clock::time_point due);
  // Delivers it as soon as the job's earlier events are out.
  void schedule_now(StreamEvent event) { schedule(std::move(event), Clock::now()); }

 private:
  struct Entry {
    Clock::time_point due;
    std::uint64_t sequence;
    StreamEvent event;
    bool operator>(const Entry& other) const {
      return due != other.due ? due > other.due : sequence > other.sequence;
    }
  };
  void loop();

  EventSink sink_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue_;
  std::map<std::int64_t, Clock::time_point> last_due_by_job_;
  std::uint64_t next_sequence_ = 0;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace nnm::jobs
