// The WebSocket /ws against `nnm serve`: the stream of a modes job and of a simulation, late subscribers, cancellation,
// and every protocol error.
#include <gtest/gtest.h>

#include "server/ws/pose_frame.hpp"
#include "tests/server/support/api_helpers.hpp"
#include "tests/server/support/server_process.hpp"

namespace nnm::test {
namespace {

using namespace std::chrono_literals;

class Ws : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { server_ = new ServerProcess(scratch_dir("ws"), {"--max-duration", "600000"}); }
  static void TearDownTestSuite() {
    delete server_;
    server_ = nullptr;
  }
  static unsigned short port() { return server_->port(); }
  static inline ServerProcess* server_ = nullptr;
};

struct Stream {
  std::vector<nlohmann::json> messages;  // text messages in order
  std::vector<ws::PoseFrame> frames;
  std::vector<std::chrono::steady_clock::time_point> frame_arrivals;
  std::optional<nlohmann::json> end;
};

// Everything the client receives for `job` up to its "end" message.
Stream read_stream(WsClient& client, std::int64_t job, std::chrono::seconds timeout = 60s) {
  Stream stream;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!stream.end && std::chrono::steady_clock::now() < deadline) {
    const std::optional<WsMessage> message = client.read(1000ms);
    if (!message) {
      if (client.closed()) break;
      continue;
    }
    if (message->binary) {
      ws::PoseFrame frame;
      EXPECT_TRUE(ws::decode_pose_frame(message->data, frame));
      stream.frames.push_back(frame);
      stream.frame_arrivals.push_back(std::chrono::steady_clock::now());
      continue;
    }
    nlohmann::json json = message->json();
    EXPECT_EQ(json["job"], job) << json.dump();
    if (json["type"] == "end") stream.end = json;
    stream.messages.push_back(std::move(json));
  }
  return stream;
}

std::vector<nlohmann::json> of_type(const Stream& stream, const std::string& type) {
  std::vector<nlohmann::json> out;
  for (const nlohmann::json& m : stream.messages)
    if (m["type"] == type) out.push_back(m);
  return out;
}

TEST_F(Ws, ModesJobStreamsEveryGeneratorPointOnceThenTheEnd) {
  HttpClient http(port());
  WsClient client(port());
  const HttpAnswer posted = http.post("/api/modes", small_modes(6));
  ASSERT_EQ(posted.status, 202) << posted.body;
  const std::int64_t job = posted.json()["job"];
  client.send({{"type", "subscribe"}, {"job", job}});
  const Stream stream = read_stream(client, job);
  ASSERT_TRUE(stream.end) << "no end message";
  EXPECT_EQ((*stream.end)["state"], "done");
  EXPECT_EQ((*stream.end)["result"], "/api/results/" + std::to_string(job));
  EXPECT_TRUE((*stream.end)["error"].is_null());
  ASSERT_FALSE(stream.messages.empty());
  EXPECT_EQ(stream.messages.front()["type"], "state");  // the latest state first
  EXPECT_EQ(of_type(stream, "state").back()["state"], "done");
  for (const nlohmann::json& p : of_type(stream, "progress")) {
    EXPECT_GE(p["progress"].get<double>(), 0.0);
    EXPECT_LE(p["progress"].get<double>(), 1.0);
  }

  const nlohmann::json result = http.get("/api/results/" + std::to_string(job)).json();
  std::map<int, std::vector<nlohmann::json>> streamed;
  for (const nlohmann::json& m : of_type(stream, "generator_point")) streamed[m["generator"]].push_back(m["point"]);
  ASSERT_EQ(result["generators"].size(), 4u);
  int total = 0;
  for (const nlohmann::json& generator : result["generators"]) {
    const int index = generator["index"];
    // The streamed points are the result's, in the order found, each exactly once (same serialiser: equal JSON).
    ASSERT_EQ(streamed[index].size(), generator["points"].size()) << "generator " << index;
    for (std::size_t i = 0; i < streamed[index].size(); ++i) EXPECT_EQ(streamed[index][i], generator["points"][i]);
    total += static_cast<int>(generator["points"].size());
  }
  EXPECT_EQ((*stream.end)["metrics"]["points"], total);

  // A late subscriber first gets what it missed: the state, every point, the end.
  WsClient late(port());
  late.send({{"type", "subscribe"}, {"job", job}});
  const Stream replay = read_stream(late, job, 10s);
  ASSERT_TRUE(replay.end);
  EXPECT_EQ(replay.messages.front()["type"], "state");
  EXPECT_EQ(replay.messages.front()["state"], "done");
  EXPECT_EQ(of_type(replay, "generator_point").size(), static_cast<std::size_t>(total));
  EXPECT_EQ(*replay.end, *stream.end);
}

TEST_F(Ws, SimulationStreamsPoseFramesAtMostAtTheRequestedRateAndNeverAheadOfRealTime) {
  HttpClient http(port());
  WsClient client(port());
  const double duration_s = 2.0, sample_rate_Hz = 240.0, rate_hz = 60.0;
  const auto posted_at = std::chrono::steady_clock::now();
  const HttpAnswer posted = http.post("/api/simulations", moving_simulation(duration_s, sample_rate_Hz));
  ASSERT_EQ(posted.status, 202) << posted.body;
  const std::int64_t job = posted.json()["job"];
  client.send({{"type", "subscribe"}, {"job", job}, {"rate_hz", rate_hz}});
  const Stream stream = read_stream(client, job);
  ASSERT_TRUE(stream.end);
  EXPECT_EQ((*stream.end)["state"], "done");
  const nlohmann::json result = http.get("/api/results/" + std::to_string(job)).json();
  EXPECT_EQ((*stream.end)["metrics"], result["metrics"]);

  // How many frames arrive depends on the machine's load (a client that falls behind gets the latest frame); what
  // holds under any load: each is the result's frame of its index, in order, at most rate_hz in simulated time, the
  // last within 1 / rate_hz of the result's last, none before its time.
  const nlohmann::json& t = result["frames"]["t"];
  const nlohmann::json& q = result["frames"]["q"];
  const nlohmann::json& theta = result["frames"]["theta"];
  const nlohmann::json& tcp = result["frames"]["tcp"];
  ASSERT_FALSE(stream.frames.empty());
  EXPECT_LE(stream.frames.size(), static_cast<std::size_t>(duration_s * rate_hz) + 1);
  for (std::size_t i = 0; i < stream.frames.size(); ++i) {
    const ws::PoseFrame& frame = stream.frames[i];
    EXPECT_EQ(frame.job, static_cast<std::uint32_t>(job));
    ASSERT_EQ(frame.q_rad.size(), 4);
    ASSERT_LT(frame.index, t.size());
    // The frame is the result's frame of the same index, rounded to float32 (relative 6e-8; |q| < 2 rad, |p| < 1 m).
    EXPECT_NEAR(frame.t_s, t[frame.index].get<double>(), 1e-6);
    for (int j = 0; j < 4; ++j) {
      EXPECT_NEAR(frame.q_rad[j], q[frame.index][j].get<double>(), 2e-7);
      EXPECT_NEAR(frame.theta_rad[j], theta[frame.index][j].get<double>(), 2e-7);
    }
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(frame.p_WTcp_W[k], tcp[frame.index][k].get<double>(), 1e-7);
    if (i > 0) {
      EXPECT_GT(frame.index, stream.frames[i - 1].index);
      // 1e-6 s: the rounding of t to float32 in the frame.
      EXPECT_GE(frame.t_s - stream.frames[i - 1].t_s, 1.0 / rate_hz - 1e-6) << "frame " << frame.index;
    }
    // Paced from the first computed frame (t = 0, after the POST): frame i no earlier than t_i after the POST.
    EXPECT_GE(std::chrono::duration<double>(stream.frame_arrivals[i] - posted_at).count(), frame.t_s - 1e-3) << "frame " << frame.index;
  }
  EXPECT_GE(stream.frames.back().t_s, t.back().get<double>() - 1.0 / rate_hz - 1e-6);
}

TEST_F(Ws, CancelEndsTheStream) {
  HttpClient http(port());
  WsClient client(port());
  const std::int64_t job = http.post("/api/simulations", long_simulation(92.0)).json()["job"];
  client.send({{"type", "subscribe"}, {"job", job}});
  ASSERT_EQ(wait_for_job(http, job, "running")["state"], "running");
  EXPECT_EQ(http.del("/api/jobs/" + std::to_string(job)).json()["state"], "cancelled");
  const Stream stream = read_stream(client, job, 10s);
  ASSERT_TRUE(stream.end);
  EXPECT_EQ((*stream.end)["state"], "cancelled");
  EXPECT_TRUE((*stream.end)["result"].is_null());
}

TEST_F(Ws, ProtocolErrorsAreAnsweredAndPingIsPonged) {
  WsClient client(port());
  auto error_for = [&](const std::string& text) {
    client.send_raw(text);
    const std::optional<nlohmann::json> error = client.read_until_type("error", 5000ms);
    EXPECT_TRUE(error) << text;
    return error ? (*error)["error"] : nlohmann::json();
  };
  client.send({{"type", "ping"}});
  EXPECT_TRUE(client.read_until_type("pong", 5000ms));
  EXPECT_EQ(error_for("{not json")["code"], "malformed_json");
  EXPECT_EQ(error_for("[1]")["code"], "malformed_json");
  EXPECT_EQ(error_for(R"({"job": 1})")["field"], "type");
  const nlohmann::json unknown_type = error_for(R"({"type": "dance"})");
  EXPECT_EQ(unknown_type["code"], "out_of_range");
  EXPECT_EQ(unknown_type["field"], "type");
  const nlohmann::json missing_job = error_for(R"({"type": "subscribe"})");
  EXPECT_EQ(missing_job["code"], "missing_field");
  EXPECT_EQ(missing_job["field"], "job");
  EXPECT_EQ(error_for(R"({"type": "subscribe", "job": "7"})")["code"], "wrong_type");
  EXPECT_EQ(error_for(R"({"type": "subscribe", "job": 0})")["code"], "wrong_type");
  const nlohmann::json unknown_job = error_for(R"({"type": "subscribe", "job": 987654})");
  EXPECT_EQ(unknown_job["code"], "not_found");
  EXPECT_EQ(unknown_job["field"], "job");
  const nlohmann::json rate = error_for(R"({"type": "subscribe", "job": 1, "rate_hz": 5000})");
  EXPECT_EQ(rate["code"], "out_of_range");
  EXPECT_EQ(rate["field"], "rate_hz");
  const nlohmann::json extra = error_for(R"({"type": "subscribe", "job": 1, "colour": "red"})");
  EXPECT_EQ(extra["code"], "unknown_field");
  EXPECT_EQ(extra["field"], "colour");
  const nlohmann::json ping_extra = error_for(R"({"type": "ping", "job": 1})");
  EXPECT_EQ(ping_extra["code"], "unknown_field");
  EXPECT_EQ(ping_extra["field"], "job");
  client.send_raw("binary", true);
  EXPECT_EQ(client.read_until_type("error", 5000ms).value_or(nlohmann::json())["error"]["code"], "wrong_type");
  // Still connected after all that.
  client.send({{"type", "ping"}});
  EXPECT_TRUE(client.read_until_type("pong", 5000ms));
  // A message over 64 KiB closes the connection.
  client.send_raw(std::string(65 * 1024, ' '));
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (!client.closed() && std::chrono::steady_clock::now() < deadline) client.read(200ms);
  EXPECT_TRUE(client.closed());
}

TEST(WsPing, AClientThatDoesNotAnswerPingsIsDropped) {
  ServerProcess server(scratch_dir("ws_ping"), {"--ws-ping-timeout", "2"});
  HttpClient http(server.port());
  WsClient silent(server.port());  // never reads, so never answers the server's ping
  const auto sessions = [&] { return http.get("/api/health").json()["ws"]["sessions"].get<int>(); };
  const auto start = std::chrono::steady_clock::now();
  while (sessions() != 1 && std::chrono::steady_clock::now() - start < 2s) std::this_thread::sleep_for(10ms);
  ASSERT_EQ(sessions(), 1);
  while (sessions() != 0 && std::chrono::steady_clock::now() - start < 10s) std::this_thread::sleep_for(50ms);
  const double dropped_after_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(sessions(), 0);
  // Pinged after 1 s of silence, dropped after 2 s; 1 s of slack for a loaded machine.
  EXPECT_GT(dropped_after_s, 1.9);
  EXPECT_LT(dropped_after_s, 3.0);
  while (!silent.closed() && std::chrono::steady_clock::now() - start < 10s) silent.read(100ms);
  EXPECT_TRUE(silent.closed());
}

}  // namespace
}  // namespace nnm::test
