#include "server/ws/hub.hpp"

#include <algorithm>

#include "server/ws/session.hpp"

namespace nnm::ws {

Hub::Hub(Lookup lookup, std::size_t finished_streams_kept)
    : lookup_(std::move(lookup)), finished_streams_kept_(finished_streams_kept) {}

void Hub::send_frame_if_due(Subscriber& subscriber, std::int64_t job, double t_s, const std::shared_ptr<const std::string>& frame) {
  // A frame within a microsecond of its slot counts as on time (rounding of t).
  if (t_s + 1e-6 < subscriber.next_frame_t_s) return;
  const double next = subscriber.next_frame_t_s + subscriber.frame_interval_s;
  subscriber.next_frame_t_s = next < t_s ? t_s + subscriber.frame_interval_s : next;
  if (auto session = subscriber.session.lock()) session->send_frame(job, frame);
}

void Hub::publish(const jobs::StreamEvent& event) {
  using Kind = jobs::StreamEvent::Kind;
  std::lock_guard lock(mutex_);
  Stream& stream = streams_[event.job];
  switch (event.kind) {
    case Kind::state: stream.state = event.payload; break;
    case Kind::progress: stream.state = event.replay_state; break;
    case Kind::point: stream.points.push_back(event.payload); break;
    case Kind::frame: stream.last_frame = event.payload; break;
    case Kind::end: stream.end = event.payload; break;
  }
  for (Subscriber& subscriber : stream.subscribers) {
    if (event.kind == Kind::frame) {
      send_frame_if_due(subscriber, event.job, event.t_s, event.payload);
    } else if (auto session = subscriber.session.lock()) {
      session->send_text(event.payload);
    }
  }
  if (event.kind == Kind::end) {
    stream.subscribers.clear();
    finished_.push_back(event.job);
    forget_old_streams_locked();
  }
}

void Hub::forget_old_streams_locked() {
  while (finished_.size() > finished_streams_kept_) {
    streams_.erase(finished_.front());
    finished_.pop_front();
  }
}

bool Hub::subscribe(const std::shared_ptr<Session>& session, std::int64_t job, double rate_hz) {
  std::lock_guard lock(mutex_);
  auto found = streams_.find(job);
  if (found == streams_.end()) {
    // Nothing streamed here yet (or long ago): the job's stored state decides.
    const jobs::JobReplay replay = lookup_(job);
    if (!replay.found) return false;
    for (const auto& message : replay.messages) session->send_text(message);
    if (replay.final) return true;
    found = streams_.emplace(job, Stream{}).first;
    found->second.state = replay.messages.front();
  } else {
    Stream& stream = found->second;
    if (stream.state) session->send_text(stream.state);
    for (const auto& point : stream.points) session->send_text(point);
    if (stream.last_frame) session->send_frame(job, stream.last_frame);
    if (stream.end) {
      session->send_text(stream.end);
      return true;
    }
  }
  std::vector<Subscriber>& subscribers = found->second.subscribers;
  subscribers.erase(std::remove_if(subscribers.begin(), subscribers.end(), [&](const Subscriber& s) { return s.key == session.get(); }),
                    subscribers.end());
  subscribers.push_back({session.get(), session, 1.0 / rate_hz});
  return true;
}

void Hub::unsubscribe(const Session* session, std::int64_t job) {
  std::lock_guard lock(mutex_);
  const auto found = streams_.find(job);
  if (found == streams_.end()) return;
  std::vector<Subscriber>& subscribers = found->second.subscribers;
  subscribers.erase(std::remove_if(subscribers.begin(), subscribers.end(), [&](const Subscriber& s) { return s.key == session; }),
                    subscribers.end());
}

void Hub::join(const Session*) {
  std::lock_guard lock(mutex_);
  ++sessions_;
}

void Hub::leave(const Session* session) {
  std::lock_guard lock(mutex_);
  --sessions_;
  for (auto& [job, stream] : streams_)
    stream.subscribers.erase(std::remove_if(stream.subscribers.begin(), stream.subscribers.end(),
                                            [&](const Subscriber& s) { return s.key == session; }),
                             stream.subscribers.end());
}

HubStats Hub::stats() {
  std::lock_guard lock(mutex_);
  HubStats stats{sessions_, 0, slow_disconnects_.load()};
  for (const auto& [job, stream] : streams_) stats.subscriptions += stream.subscribers.size();
  return stats;
}

}  // namespace nnm::ws
