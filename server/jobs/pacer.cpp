#include "server/jobs/pacer.hpp"

namespace nnm::jobs {

Pacer::Pacer(EventSink sink) : sink_(std::move(sink)), thread_([this] { loop(); }) {}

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
    Clock::time_point& last = last_due_by_job_[event.job];
    if (due < last) due = last;
    last = due;
    if (event.kind == StreamEvent::Kind::end) last_due_by_job_.erase(event.job);
    queue_.push({due, next_sequence_++, std::move(event)});
  }
  wake_.notify_all();
}

void Pacer::loop() {
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    if (queue_.empty()) {
      wake_.wait(lock);
      continue;
    }
    const Clock::time_point due = queue_.top().due;
    if (Clock::now() < due) {
      wake_.wait_until(lock, due);
      continue;
    }
    const StreamEvent event = queue_.top().event;
    queue_.pop();
    lock.unlock();
    sink_(event);
    lock.lock();
  }
}

}  // namespace nnm::jobs
