// WebSocket clients that leave while a job streams to them (issue 9: the hub deadlocked when a session's last owner
// was the publishing thread): dozens of subscribe-and-leave rounds, by TCP reset and by normal close, at 100 and
// 1000 Hz, then the server still answers and stops on SIGTERM.
#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/websocket/stream.hpp>
#include <atomic>
#include <csignal>
#include <thread>

#include "tests/server/support/api_helpers.hpp"
#include "tests/server/support/server_process.hpp"

namespace nnm::test {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
using tcp = asio::ip::tcp;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

enum class Leave { reset, normal_close };

// Runs the context until `done` or the timeout; false on timeout (a server that stopped answering).
bool run_until_done(asio::io_context& io, const bool& done, std::chrono::milliseconds timeout) {
  io.restart();
  const auto deadline = Clock::now() + timeout;
  while (!done && Clock::now() < deadline) io.run_one_for(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()));
  return done;
}

// Connects, subscribes at rate_hz, stays 20 ms (frames arriving), leaves; false when a step timed out.
bool subscribe_and_leave(unsigned short port, std::int64_t job, double rate_hz, Leave leave) {
  asio::io_context io;
  beast::websocket::stream<beast::tcp_stream> ws(io);
  beast::get_lowest_layer(ws).connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
  bool done = false;
  beast::error_code error;
  ws.async_handshake("127.0.0.1", "/ws", [&](beast::error_code e) { error = e, done = true; });
  if (!run_until_done(io, done, 10s) || error) return false;
  const std::string subscribe = nlohmann::json({{"type", "subscribe"}, {"job", job}, {"rate_hz", rate_hz}}).dump();
  done = false;
  ws.async_write(asio::buffer(subscribe), [&](beast::error_code e, std::size_t) { error = e, done = true; });
  if (!run_until_done(io, done, 10s) || error) return false;
  std::this_thread::sleep_for(20ms);
  tcp::socket& socket = beast::get_lowest_layer(ws).socket();
  if (leave == Leave::reset) {
    socket.set_option(tcp::socket::linger(true, 0));  // close() then sends RST, not FIN
    socket.close(error);
    return true;
  }
  done = false;
  // Sends the close frame, then reads (and discards) frames until the server's close frame.
  ws.async_close(beast::websocket::close_code::normal, [&](beast::error_code e) { error = e, done = true; });
  return run_until_done(io, done, 10s);
}

// Subscribes client to job; true once a pose frame arrives within `within`.
bool subscribe_until_pose_frame(WsClient& client, std::int64_t job, double rate_hz, Clock::duration within) {
  client.send({{"type", "subscribe"}, {"job", job}, {"rate_hz", rate_hz}});
  for (const auto deadline = Clock::now() + within; Clock::now() < deadline;)
    if (const std::optional<WsMessage> message = client.read(1000ms); message && message->binary) return true;
  return false;
}

TEST(HubLeave, ClientsLeavingMidStreamNeitherFreezeTheServerNorKeepItFromStopping) {
  ServerProcess server(scratch_dir("hub_leave"), {"--shutdown-grace", "0"});
  HttpClient http(server.port());
  // The stream: 60 s at 1 kHz, the arm released on mode 1 of candidate 2 at 0.44 J with link damping 0.05.
  nlohmann::json simulation = moving_simulation(60.0, 1000.0);
  simulation["initial"]["energy"] = 0.44;
  simulation["controller"] = {{"type", "free"}, {"d", 0.05}};
  const HttpAnswer posted = http.post("/api/simulations", simulation);
  ASSERT_EQ(posted.status, 202) << posted.body;
  const std::int64_t job = posted.json()["job"];
  // Rounds start once frames stream (the mode is computed first).
  WsClient watcher(server.port());
  ASSERT_TRUE(subscribe_until_pose_frame(watcher, job, 1000.0, 120s)) << "no pose frame within 120 s";

  // Four clients at a time, each leaving kRounds times: the publisher must be mid-send to a session as its last
  // other owner lets go.
  constexpr int kClients = 4, kRounds = 40;
  std::atomic<int> timed_out{0};
  std::vector<std::thread> clients;
  for (int c = 0; c < kClients; ++c)
    clients.emplace_back([&, c] {
      for (int round = 0; round < kRounds; ++round) {
        const double rate_hz = (round + c) % 2 == 0 ? 100.0 : 1000.0;
        const Leave leave = (round / 2 + c) % 2 == 0 ? Leave::reset : Leave::normal_close;
        if (!subscribe_and_leave(server.port(), job, rate_hz, leave)) return void(++timed_out);
      }
    });
  for (std::thread& client : clients) client.join();
  EXPECT_EQ(timed_out, 0) << "the server stopped answering WebSocket clients";
  const HttpAnswer health = http.request(beast::http::verb::get, "/api/health", "", 10s);
  EXPECT_EQ(health.status, 200);
  // Unharmed: still computing, or done (a job does not hold its worker while its 60 s stream plays, so on a fast
  // machine it is done within the rounds: asserting "running" failed there), and its stream still plays in real time.
  const std::string state = http.request(beast::http::verb::get, "/api/jobs/" + std::to_string(job), "", 10s).json()["state"];
  EXPECT_TRUE(state == "running" || state == "done") << state;
  WsClient late(server.port());
  EXPECT_TRUE(subscribe_until_pose_frame(late, job, 100.0, 10s)) << "a client subscribing after the rounds got no pose frame";
  EXPECT_EQ(server.stop(SIGTERM), 0) << server.output();
}

}  // namespace
}  // namespace nnm::test
