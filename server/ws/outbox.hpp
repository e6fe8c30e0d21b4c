#pragma once
// A WebSocket client's bounded send queue: pose frames keep only the latest per job, other messages drop the oldest.
// Not thread-safe: the session touches it on its strand only.
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>

namespace nnm::ws {

struct OutMessage {
  std::shared_ptr<const std::string> bytes;
  bool binary = false;
  std::int64_t frame_job = -1;  // the job of a pose frame, -1 for a text message
};

class Outbox {
 public:
  explicit Outbox(std::size_t max_text_messages) : max_text_messages_(max_text_messages) {}
  // Queues a text message; when max_text_messages wait already, the oldest of them is dropped.
  void push_text(std::shared_ptr<const std::string> message);
  // Queues a pose frame of that job, replacing (dropping) a frame of the same job still waiting.
  void push_frame(std::int64_t job, std::shared_ptr<const std::string> frame);
  // The oldest waiting message.
  std::optional<OutMessage> pop();
  bool empty() const { return queue_.empty(); }
  std::size_t size() const { return queue_.size(); }
  std::uint64_t dropped_text() const { return dropped_text_; }
  std::uint64_t dropped_frames() const { return dropped_frames_; }

 private:
  const std::size_t max_text_messages_;
  std::deque<OutMessage> queue_;
  std::size_t text_count_ = 0;
  std::uint64_t dropped_text_ = 0;
  std::uint64_t dropped_frames_ = 0;
};

}  // namespace nnm::ws
