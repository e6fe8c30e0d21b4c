// The WebSocket send queue: pose frames keep only the latest per job, text messages drop the oldest, order is kept.
#include <gtest/gtest.h>

#include "server/ws/outbox.hpp"

namespace nnm::ws {
namespace {

std::shared_ptr<const std::string> text(const std::string& s) { return std::make_shared<const std::string>(s); }

TEST(Outbox, KeepsOnlyTheLatestFrameOfAJobAndTheOrderOfTheRest) {
  Outbox outbox(8);
  outbox.push_text(text("a"));
  outbox.push_frame(1, text("f1"));
  outbox.push_frame(2, text("g1"));
  outbox.push_text(text("b"));
  outbox.push_frame(1, text("f2"));  // replaces f1, queued after b
  EXPECT_EQ(outbox.dropped_frames(), 1u);
  const std::vector<std::string> expected = {"a", "g1", "b", "f2"};
  for (const std::string& want : expected) {
    const auto got = outbox.pop();
    ASSERT_TRUE(got);
    EXPECT_EQ(*got->bytes, want);
    EXPECT_EQ(got->binary, want[0] == 'f' || want[0] == 'g');
  }
  EXPECT_TRUE(outbox.empty());
}

TEST(Outbox, DropsTheOldestTextMessageWhenFull) {
  Outbox outbox(3);
  outbox.push_frame(7, text("frame"));
  for (const char* s : {"1", "2", "3", "4", "5"}) outbox.push_text(text(s));
  EXPECT_EQ(outbox.dropped_text(), 2u);
  EXPECT_EQ(outbox.size(), 4u);  // 3 texts + the frame, which text pressure never drops
  std::vector<std::string> order;
  while (auto m = outbox.pop()) order.push_back(*m->bytes);
  EXPECT_EQ(order, (std::vector<std::string>{"frame", "3", "4", "5"}));
}

}  // namespace
}  // namespace nnm::ws
