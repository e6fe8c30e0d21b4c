#include "server/ws/hub.hpp"

#include <exception>
#include <iostream>

#include "server/api/errors_json.hpp"
#include "server/jobs/job_messages.hpp"

namespace nnm::ws {
namespace {

std::shared_ptr<const std::string> error_text(const api::ApiError& error) {
  return std::make_shared<const std::string>(jobs::error_message(error).dump());
}

}  // namespace

Hub::Hub(Lookup lookup, jobs::WorkerPool& blocking, std::size_t finished_streams_kept)
    : lookup_(std::move(lookup)), blocking_(blocking), finished_streams_kept_(finished_streams_kept) {}

bool Hub::frame_due(Subscription& subscription, double t_s) {
  // A frame within a microsecond of its slot counts as on time (rounding of t).
  if (t_s + 1e-6 < subscription.next_frame_t_s) return false;
  subscription.next_frame_t_s = t_s + subscription.frame_interval_s;
  return true;
}

void Hub::send(HubClient& client, std::int64_t job, const Outgoing& outgoing) {
  if (outgoing.frame) {
    client.send_frame(job, outgoing.message);
  } else {
    client.send_text(outgoing.message);
  }
}

void Hub::send_all(HubClient& client, std::int64_t job, const std::vector<Outgoing>& messages) {
  for (const Outgoing& outgoing : messages) send(client, job, outgoing);
}

void Hub::publish(const jobs::StreamEvent& event) {
  using Kind = jobs::StreamEvent::Kind;
  // Declared before the locks: a client whose last owner this is is destroyed (and leaves) after they are released.
  std::vector<std::shared_ptr<HubClient>> recipients;
  std::lock_guard delivery(delivery_mutex_);
  {
    std::lock_guard lock(mutex_);
    Stream& stream = streams_[event.job];
    switch (event.kind) {
      case Kind::state: stream.state = event.payload; break;
      case Kind::progress: stream.state = event.replay_state; break;
      case Kind::point: stream.points.push_back(event.payload); break;
      case Kind::frame:
        stream.last_frame = event.payload;
        stream.last_frame_t_s = event.t_s;
        break;
      case Kind::end: stream.end = event.payload; break;
    }
    for (Subscription& subscription : stream.subscriptions)
      if (event.kind != Kind::frame || frame_due(subscription, event.t_s))
        if (std::shared_ptr<HubClient> client = subscription.client.lock()) recipients.push_back(std::move(client));
    if (event.kind == Kind::end) {
      stream.subscriptions.clear();
      finished_.push_back(event.job);
      forget_old_streams_locked();
    }
  }
  const Outgoing message{event.payload, event.kind == Kind::frame};
  for (const std::shared_ptr<HubClient>& client : recipients) send(*client, event.job, message);
}

void Hub::forget_old_streams_locked() {
  while (finished_.size() > finished_streams_kept_) {
    streams_.erase(finished_.front());
    finished_.pop_front();
  }
}

void Hub::replay_and_subscribe_locked(Stream& stream, const std::shared_ptr<HubClient>& client, double rate_hz,
                                      std::vector<Outgoing>& replay) {
  if (stream.state) replay.push_back({stream.state, false});
  for (const auto& point : stream.points) replay.push_back({point, false});
  if (stream.last_frame) replay.push_back({stream.last_frame, true});
  if (stream.end) {
    replay.push_back({stream.end, false});
    return;
  }
  std::vector<Subscription>& subscriptions = stream.subscriptions;
  std::erase_if(subscriptions, [&](const Subscription& s) { return s.key == client.get(); });
  Subscription& subscription = subscriptions.emplace_back(Subscription{client.get(), client, 1.0 / rate_hz});
  // The replayed frame counts: the next one streamed is at least the interval after it.
  if (stream.last_frame) subscription.next_frame_t_s = stream.last_frame_t_s + subscription.frame_interval_s;
}

void Hub::subscribe(const std::shared_ptr<HubClient>& client, std::int64_t job, double rate_hz) {
  if (subscribe_to_stream(client, job, rate_hz)) return;
  // Nothing streamed here yet (or long ago): the job's stored state decides.
  const bool queued = blocking_.submit([this, client, job, rate_hz] { subscribe_from_store(client, job, rate_hz); });
  if (!queued) client->send_text(error_text(api::shutting_down_error()));
}

bool Hub::subscribe_to_stream(const std::shared_ptr<HubClient>& client, std::int64_t job, double rate_hz) {
  std::vector<Outgoing> replay;
  std::lock_guard delivery(delivery_mutex_);
  {
    std::lock_guard lock(mutex_);
    const auto found = streams_.find(job);
    if (found == streams_.end()) return false;
    replay_and_subscribe_locked(found->second, client, rate_hz, replay);
  }
  send_all(*client, job, replay);
  return true;
}

void Hub::subscribe_from_store(const std::shared_ptr<HubClient>& client, std::int64_t job, double rate_hz) {
  jobs::JobReplay stored;
  try {
    stored = lookup_(job);
  } catch (const std::exception& e) {
    std::cerr << "nnm serve: error: subscribing to job " << job << ": " << e.what() << std::endl;
    return client->send_text(error_text({500, "internal", e.what(), ""}));
  }
  if (!stored.found) return client->send_text(error_text({404, "not_found", "job " + std::to_string(job) + " not found", "job"}));
  std::vector<Outgoing> replay;
  std::lock_guard delivery(delivery_mutex_);
  {
    std::lock_guard lock(mutex_);
    // The job may have published while the store was read: then its stream is the fresher account.
    auto found = streams_.find(job);
    if (found == streams_.end() && !stored.final) {
      found = streams_.emplace(job, Stream{}).first;
      found->second.state = stored.messages.front();
    }
    if (found != streams_.end()) {
      replay_and_subscribe_locked(found->second, client, rate_hz, replay);
    } else {
      for (const auto& message : stored.messages) replay.push_back({message, false});
    }
  }
  send_all(*client, job, replay);
}

void Hub::unsubscribe(const HubClient* client, std::int64_t job) {
  std::lock_guard lock(mutex_);
  const auto found = streams_.find(job);
  if (found == streams_.end()) return;
  std::erase_if(found->second.subscriptions, [&](const Subscription& s) { return s.key == client; });
}

void Hub::join() {
  std::lock_guard lock(mutex_);
  ++sessions_;
}

void Hub::leave(const HubClient* client) {
  std::lock_guard lock(mutex_);
  --sessions_;
  for (auto& [job, stream] : streams_) std::erase_if(stream.subscriptions, [&](const Subscription& s) { return s.key == client; });
}

HubStats Hub::stats() {
  std::lock_guard lock(mutex_);
  HubStats stats{sessions_, 0, slow_disconnects_.load()};
  for (const auto& [job, stream] : streams_) stats.subscriptions += stream.subscriptions.size();
  return stats;
}

}  // namespace nnm::ws
