#pragma once
// Fans job stream events out to subscribed WebSocket sessions and keeps what a late subscriber must first get:
// the latest state, every generator point, the latest pose frame and the end. Thread-safe. Never calls into a client
// (nor lets one be destroyed) while holding its state lock: a client's destructor leaves the hub.
#include <atomic>
#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "server/jobs/job_service.hpp"
#include "server/jobs/stream_event.hpp"
#include "server/jobs/worker_pool.hpp"

namespace nnm::ws {

// What the hub sends to: a WebSocket session (or a test's stand-in). Every call is thread-safe and only queues.
class HubClient {
 public:
  virtual ~HubClient() = default;
  virtual void send_text(std::shared_ptr<const std::string> message) = 0;
  virtual void send_frame(std::int64_t job, std::shared_ptr<const std::string> frame) = 0;
};

struct HubStats {
  std::size_t sessions = 0;
  std::size_t subscriptions = 0;
  std::uint64_t slow_disconnects = 0;
};

class Hub {
 public:
  // lookup: a job's state (and end) when the hub has no stream of it, e.g. one finished before this process started;
  // it reads the store, so it runs on `blocking`, which must stop before the hub goes.
  using Lookup = std::function<jobs::JobReplay(std::int64_t job)>;
  Hub(Lookup lookup, jobs::WorkerPool& blocking, std::size_t finished_streams_kept = 32);

  // From the pacer: forward to the job's subscribers and remember for replay.
  void publish(const jobs::StreamEvent& event);
  // Sends the replay, then streams; pose frames at most rate_hz (simulated time). An unknown job is answered with a
  // not_found error message. Returns at once: a job this process has no stream of is looked up on the blocking pool.
  void subscribe(const std::shared_ptr<HubClient>& client, std::int64_t job, double rate_hz);
  void unsubscribe(const HubClient* client, std::int64_t job);
  void join();
  // Every subscription of a closing client.
  void leave(const HubClient* client);
  void count_slow_disconnect() { ++slow_disconnects_; }
  HubStats stats();

 private:
  struct Subscription {
    const HubClient* key;
    std::weak_ptr<HubClient> client;
    double frame_interval_s;
    double next_frame_t_s = -std::numeric_limits<double>::infinity();
  };
  struct Stream {
    std::shared_ptr<const std::string> state;
    std::vector<std::shared_ptr<const std::string>> points;
    std::shared_ptr<const std::string> last_frame;
    double last_frame_t_s = 0.0;
    std::shared_ptr<const std::string> end;
    std::vector<Subscription> subscriptions;
  };
  // One message to send once mutex_ is released.
  struct Outgoing {
    std::shared_ptr<const std::string> message;
    bool frame;
  };
  static bool frame_due(Subscription& subscription, double t_s);
  // Queues the stream's replay for the client and, unless it ended, subscribes it. Caller holds mutex_.
  static void replay_and_subscribe_locked(Stream& stream, const std::shared_ptr<HubClient>& client, double rate_hz,
                                          std::vector<Outgoing>& replay);
  static void send(HubClient& client, std::int64_t job, const Outgoing& outgoing);
  static void send_all(HubClient& client, std::int64_t job, const std::vector<Outgoing>& messages);
  // False when this process has no stream of the job.
  bool subscribe_to_stream(const std::shared_ptr<HubClient>& client, std::int64_t job, double rate_hz);
  // On the blocking pool: the stored state of a job this process has no stream of.
  void subscribe_from_store(const std::shared_ptr<HubClient>& client, std::int64_t job, double rate_hz);
  void forget_old_streams_locked();

  Lookup lookup_;
  jobs::WorkerPool& blocking_;
  const std::size_t finished_streams_kept_;
  // Held from collecting a delivery to having queued it (publish, replay), so every client gets a job's messages in
  // the order they were published. Taken before mutex_; join, leave, unsubscribe and stats never take it.
  std::mutex delivery_mutex_;
  std::mutex mutex_;
  std::map<std::int64_t, Stream> streams_;
  std::deque<std::int64_t> finished_;  // oldest first
  std::size_t sessions_ = 0;
  std::atomic<std::uint64_t> slow_disconnects_{0};
};

}  // namespace nnm::ws
