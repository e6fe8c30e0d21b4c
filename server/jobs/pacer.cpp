#include "server/jobs/pacer.hpp"

#include <algorithm>

namespace nnm::jobs {
namespace {

bool is_frame(const StreamEvent& event) { return event.kind == StreamEvent::Kind::frame; }

}  // namespace

Pacer::Pacer(EventSink sink, std::size_t max_queued_frames)
    : sink_(std::move(sink)), max_queued_frames_(std::max<std::size_t>(max_queued_frames, 2)), thread_([this] { loop(); }) {}

Pacer::~Pacer() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void Pacer::schedule(StreamEvent event, Clock::time_point due) {
  {
    std::lock_guard lock(mutex_);
    JobQueue& queue = queues_[event.job];
    Entry entry{due, next_sequence_++, std::move(event)};
    if (is_frame(entry.event)) {
      // A frame off the stride was kept only as the latest: this one replaces it.
      if (!queue.entries.empty() && queue.entries.back().provisional) {
        queue.entries.pop_back();
        drop_frame_locked(queue);
      }
      entry.frame_number = queue.frames_scheduled++;
      entry.provisional = entry.frame_number % queue.stride != 0;
      ++queue.frames;
      ++queued_frames_;
    }
    if (!queue.entries.empty()) entry.due = std::max(entry.due, queue.entries.back().due);
    queue.entries.push_back(std::move(entry));
    if (queued_frames_ > max_queued_frames_) thin_locked();
  }
  wake_.notify_all();
}

void Pacer::drop_frame_locked(JobQueue& queue) {
  --queue.frames;
  --queued_frames_;
  ++dropped_frames_;
}

void Pacer::thin_locked() {
  const auto fullest = std::max_element(queues_.begin(), queues_.end(),
                                         [](const auto& a, const auto& b) { return a.second.frames < b.second.frames; });
  JobQueue& queue = fullest->second;
  queue.stride *= 2;
  std::deque<Entry> kept;
  for (std::size_t i = 0; i < queue.entries.size(); ++i) {
    Entry& entry = queue.entries[i];
    if (is_frame(entry.event) && entry.frame_number % queue.stride != 0) {
      if (i + 1 < queue.entries.size()) {
        drop_frame_locked(queue);
        continue;
      }
      entry.provisional = true;  // the latest frame stays
    }
    kept.push_back(std::move(entry));
  }
  queue.entries = std::move(kept);
}

void Pacer::skip_queued_frames(std::int64_t job) {
  {
    std::lock_guard lock(mutex_);
    const auto found = queues_.find(job);
    if (found == queues_.end()) return;
    JobQueue& queue = found->second;
    std::erase_if(queue.entries, [](const Entry& entry) { return is_frame(entry.event); });
    const Clock::time_point now = Clock::now();
    for (Entry& entry : queue.entries) entry.due = std::min(entry.due, now);
    queued_frames_ -= queue.frames;
    queue.frames = 0;
    if (queue.entries.empty()) queues_.erase(found);
  }
  wake_.notify_all();
}

std::uint64_t Pacer::dropped_frames() {
  std::lock_guard lock(mutex_);
  return dropped_frames_;
}

Pacer::Queues::iterator Pacer::next_locked() {
  return std::min_element(queues_.begin(), queues_.end(), [](const auto& a, const auto& b) {
    const Entry& x = a.second.entries.front();
    const Entry& y = b.second.entries.front();
    return x.due != y.due ? x.due < y.due : x.sequence < y.sequence;
  });
}

StreamEvent Pacer::pop_locked(Queues::iterator queue, Clock::time_point now) {
  std::deque<Entry>& entries = queue->second.entries;
  auto is_overdue_frame = [now](const Entry& entry) { return is_frame(entry.event) && entry.due <= now; };
  // Behind schedule (a slow sink): of the overdue frames in a row, only the latest is still worth showing.
  while (entries.size() > 1 && is_overdue_frame(entries[0]) && is_overdue_frame(entries[1])) {
    entries.pop_front();
    drop_frame_locked(queue->second);
  }
  StreamEvent event = std::move(entries.front().event);
  entries.pop_front();
  if (is_frame(event)) {
    --queue->second.frames;
    --queued_frames_;
  }
  if (entries.empty()) queues_.erase(queue);
  return event;
}

void Pacer::loop() {
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    const auto queue = next_locked();
    if (queue == queues_.end()) {
      wake_.wait(lock);
      continue;
    }
    const Clock::time_point due = queue->second.entries.front().due;
    const Clock::time_point now = Clock::now();
    if (now < due) {
      wake_.wait_until(lock, due);
      continue;
    }
    const StreamEvent event = pop_locked(queue, now);
    lock.unlock();
    sink_(event);
    lock.lock();
  }
}

}  // namespace nnm::jobs
