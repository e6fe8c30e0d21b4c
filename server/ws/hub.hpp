#pragma once
// Fans job stream events out to subscribed WebSocket sessions and keeps what a late subscriber must first get:
// the latest state, every generator point, the latest pose frame and the end. Thread-safe.
#include <atomic>
#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include "server/jobs/job_service.hpp"
#include "server/jobs/stream_event.hpp"

namespace nnm::ws {

class Session;

struct HubStats {
  std::size_t sessions = 0;
  std::size_t subscriptions = 0;
  std::uint64_t slow_disconnects = 0;
};

class Hub {
 public:
  // lookup: a job's state (and end) when the hub has no stream of it, e.g. one finished before this process started.
  using Lookup = std::function<jobs::JobReplay(std::int64_t job)>;
  explicit Hub(Lookup lookup, std::size_t finished_streams_kept = 32);

  // From the pacer: forward to the job's subscribers and remember for replay.
  void publish(const jobs::StreamEvent& event);
  // Sends the replay, then streams; pose frames at most rate_hz (simulated time). False for an unknown job.
  bool subscribe(const std::shared_ptr<Session>& session, std::int64_t job, double rate_hz);
  void unsubscribe(const Session* session, std::int64_t job);
  void join(const Session* session);
  // Every subscription of a closing session.
  void leave(const Session* session);
  void count_slow_disconnect() { ++slow_disconnects_; }
  HubStats stats();

 private:
  struct Subscriber {
    const Session* key;
    std::weak_ptr<Session> session;
    double frame_interval_s;
    double next_frame_t_s = -std::numeric_limits<double>::infinity();
  };
  struct Stream {
    std::shared_ptr<const std::string> state;
    std::vector<std::shared_ptr<const std::string>> points;
    std::shared_ptr<const std::string> last_frame;
    std::shared_ptr<const std::string> end;
    std::vector<Subscriber> subscribers;
  };
  static void send_frame_if_due(Subscriber& subscriber, std::int64_t job, double t_s, const std::shared_ptr<const std::string>& frame);
  void forget_old_streams_locked();

  Lookup lookup_;
  const std::size_t finished_streams_kept_;
  std::mutex mutex_;
  std::map<std::int64_t, Stream> streams_;
  std::deque<std::int64_t> finished_;  // oldest first
  std::size_t sessions_ = 0;
  std::atomic<std::uint64_t> slow_disconnects_{0};
};

}  // namespace nnm::ws
