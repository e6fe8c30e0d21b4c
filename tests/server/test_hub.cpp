// The WebSocket hub with stand-in clients: a client whose last owner is the publishing thread leaves without a
// deadlock, a store that fails or does not know the job is answered with an error message, and pose frames reach a
// subscriber no closer in simulated time than 1 / rate_hz.
#include <gtest/gtest.h>

#include <cstdlib>
#include <future>
#include <iostream>

#include "server/ws/hub.hpp"

namespace nnm::ws {
namespace {

using namespace std::chrono_literals;

std::shared_ptr<const std::string> text(const std::string& s) { return std::make_shared<const std::string>(s); }

// Stops the pool before the hub declared before it goes, as the server orders them: a task the pool has run may still
// hold a client, whose destructor leaves the hub (TSan saw it leave a destroyed hub).
struct StopThePoolFirst {
  jobs::WorkerPool& pool;
  ~StopThePoolFirst() { pool.shutdown(); }
};

// Records what it is sent; leaves the hub when destroyed, as a Session does.
class FakeClient : public HubClient {
 public:
  explicit FakeClient(Hub& hub) : hub_(hub) { hub_.join(); }
  ~FakeClient() override { hub_.leave(this); }
  void send_text(std::shared_ptr<const std::string> message) override {
    std::lock_guard lock(mutex_);
    texts_.push_back(*message);
  }
  void send_frame(std::int64_t, std::shared_ptr<const std::string> frame) override {
    std::function<void()> on_frame;
    {
      std::lock_guard lock(mutex_);
      frames_.push_back(*frame);
      on_frame = on_frame_;
    }
    if (on_frame) on_frame();
  }
  void on_frame(std::function<void()> action) {
    std::lock_guard lock(mutex_);
    on_frame_ = std::move(action);
  }
  std::vector<std::string> texts() {
    std::lock_guard lock(mutex_);
    return texts_;
  }
  std::vector<std::string> frames() {
    std::lock_guard lock(mutex_);
    return frames_;
  }

 private:
  Hub& hub_;
  std::mutex mutex_;
  std::vector<std::string> texts_;
  std::vector<std::string> frames_;
  std::function<void()> on_frame_;
};

jobs::StreamEvent event(jobs::StreamEvent::Kind kind, const std::string& payload, double t_s = 0.0) {
  return {kind, 1, text(payload), text(payload), t_s};
}

// The first texts of a client within 5 s (what the blocking pool answers).
std::vector<std::string> texts_within(FakeClient& client, std::size_t count) {
  for (const auto deadline = std::chrono::steady_clock::now() + 5s; std::chrono::steady_clock::now() < deadline;) {
    if (client.texts().size() >= count) break;
    std::this_thread::sleep_for(1ms);
  }
  return client.texts();
}

TEST(Hub, AClientWhoseLastOwnerIsThePublisherLeavesWithoutDeadlock) {
  jobs::WorkerPool blocking(1);
  Hub hub([](std::int64_t) { return jobs::JobReplay{}; }, blocking);
  StopThePoolFirst stop_the_pool_first{blocking};
  hub.publish(event(jobs::StreamEvent::Kind::state, "running"));
  auto client = std::make_shared<FakeClient>(hub);
  hub.subscribe(client, 1, 1000.0);
  ASSERT_EQ(hub.stats().subscriptions, 1u);
  // The client's owner lets go while the hub sends it a frame: the hub's own reference is then the last one.
  client->on_frame([&client] { client.reset(); });
  auto published = std::async(std::launch::async, [&] { hub.publish(event(jobs::StreamEvent::Kind::frame, "f", 0.0)); });
  if (published.wait_for(10s) != std::future_status::ready) {
    std::cerr << "Hub::publish deadlocked: the client was destroyed, and left, inside it\n";
    std::abort();  // the hub's mutex stays locked: nothing after this could run
  }
  EXPECT_FALSE(client);
  EXPECT_EQ(hub.stats().sessions, 0u);
  EXPECT_EQ(hub.stats().subscriptions, 0u);
}

TEST(Hub, AStoreThatFailsOrDoesNotKnowTheJobIsAnsweredWithAnError) {
  jobs::WorkerPool blocking(1);
  Hub hub(
      [](std::int64_t job) -> jobs::JobReplay {
        if (job == 2) throw std::runtime_error("disk I/O error");
        return {};
      },
      blocking);
  StopThePoolFirst stop_the_pool_first{blocking};
  auto client = std::make_shared<FakeClient>(hub);
  EXPECT_NO_THROW(hub.subscribe(client, 2, 60.0));
  EXPECT_NO_THROW(hub.subscribe(client, 3, 60.0));
  const std::vector<std::string> answers = texts_within(*client, 2);
  ASSERT_EQ(answers.size(), 2u);
  const nlohmann::json failed = nlohmann::json::parse(answers[0]), unknown = nlohmann::json::parse(answers[1]);
  EXPECT_EQ(failed["type"], "error");
  EXPECT_EQ(failed["error"]["code"], "internal");
  EXPECT_EQ(unknown["error"]["code"], "not_found");
  EXPECT_EQ(unknown["error"]["field"], "job");
  EXPECT_EQ(hub.stats().subscriptions, 0u);
}

TEST(Hub, AStoredJobIsReplayedThenStreamed) {
  jobs::WorkerPool blocking(1);
  Hub hub([](std::int64_t) { return jobs::JobReplay{true, false, {text("stored state")}}; }, blocking);
  StopThePoolFirst stop_the_pool_first{blocking};
  auto client = std::make_shared<FakeClient>(hub);
  hub.subscribe(client, 1, 60.0);
  ASSERT_EQ(texts_within(*client, 1), std::vector<std::string>{"stored state"});
  hub.publish(event(jobs::StreamEvent::Kind::end, "end"));
  EXPECT_EQ(client->texts(), (std::vector<std::string>{"stored state", "end"}));
}

TEST(Hub, FramesAreNoCloserInSimulatedTimeThanOneOverTheRate) {
  jobs::WorkerPool blocking(1);
  Hub hub([](std::int64_t) { return jobs::JobReplay{}; }, blocking);
  StopThePoolFirst stop_the_pool_first{blocking};
  hub.publish(event(jobs::StreamEvent::Kind::state, "running"));
  auto client = std::make_shared<FakeClient>(hub);
  const double rate_hz = 60.0;
  hub.subscribe(client, 1, rate_hz);
  // 100 Hz samples: 1/60 s is not a multiple of their spacing.
  for (int i = 0; i <= 100; ++i) hub.publish(event(jobs::StreamEvent::Kind::frame, std::to_string(0.01 * i), 0.01 * i));
  const std::vector<std::string> frames = client->frames();
  ASSERT_GE(frames.size(), 2u);
  EXPECT_EQ(frames.front(), std::to_string(0.0));
  for (std::size_t i = 1; i < frames.size(); ++i)
    EXPECT_GE(std::stod(frames[i]) - std::stod(frames[i - 1]), 1.0 / rate_hz - 1e-6) << "frame " << i;
}

}  // namespace
}  // namespace nnm::ws
