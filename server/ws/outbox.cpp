#include "server/ws/outbox.hpp"

#include <algorithm>

namespace nnm::ws {

void Outbox::push_text(std::shared_ptr<const std::string> message) {
  if (max_text_messages_ == 0) {
    ++dropped_text_;
    return;
  }
  if (text_count_ >= max_text_messages_) {
    const auto oldest = std::find_if(queue_.begin(), queue_.end(), [](const OutMessage& m) { return !m.binary; });
    queue_.erase(oldest);
    --text_count_;
    ++dropped_text_;
  }
  queue_.push_back({std::move(message), false, -1});
  ++text_count_;
}

void Outbox::push_frame(std::int64_t job, std::shared_ptr<const std::string> frame) {
  const auto waiting = std::find_if(queue_.begin(), queue_.end(), [job](const OutMessage& m) { return m.frame_job == job; });
  if (waiting != queue_.end()) {
    queue_.erase(waiting);
    ++dropped_frames_;
  }
  queue_.push_back({std::move(frame), true, job});
}

std::optional<OutMessage> Outbox::pop() {
  if (queue_.empty()) return std::nullopt;
  OutMessage message = std::move(queue_.front());
  queue_.pop_front();
  if (!message.binary) --text_count_;
  return message;
}

}  // namespace nnm::ws
