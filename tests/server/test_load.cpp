// Bounded load: 50 WebSocket clients on one simulation stream at 60 Hz for 10 s while 20 clients GET a cached result
// in a loop, and one client that stops reading. Figures (frame delay and drops per client, GET latency, when the
// stalled client was dropped) go to <build>/server_load.json and stdout; the assertions are what holds on any machine
// under any load.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <boost/asio/connect.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core/buffers_to_string.hpp>
#include <boost/beast/http/read.hpp>
#include <boost/beast/http/string_body.hpp>
#include <boost/beast/http/write.hpp>
#include <fstream>
#include <numeric>
#include <thread>

#include "server/ws/pose_frame.hpp"
#include "tests/server/support/api_helpers.hpp"
#include "tests/server/support/server_process.hpp"

namespace nnm::test {
namespace {

namespace beast = boost::beast;
namespace asio = boost::asio;
using tcp = asio::ip::tcp;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

constexpr int kStreamClients = 50;
constexpr int kHttpClients = 20;
constexpr double kRateHz = 60.0;
constexpr double kDurationS = 10.0;
constexpr double kSampleRateHz = 1000.0;

const tcp::endpoint loopback(unsigned short port) { return {asio::ip::make_address("127.0.0.1"), port}; }

// A subscriber that records every pose frame's index, simulated time and arrival.
class StreamClient : public std::enable_shared_from_this<StreamClient> {
 public:
  StreamClient(asio::io_context& io, unsigned short port, std::int64_t job) : ws_(asio::make_strand(io)) {
    beast::get_lowest_layer(ws_).connect(loopback(port));
    ws_.handshake("127.0.0.1", "/ws");
    ws_.write(asio::buffer(nlohmann::json({{"type", "subscribe"}, {"job", job}, {"rate_hz", kRateHz}}).dump()));
  }
  void start() { read(); }
  void close() {
    asio::post(ws_.get_executor(), [self = shared_from_this()] {
      beast::error_code ignored;
      beast::get_lowest_layer(self->ws_).socket().close(ignored);
    });
  }
  struct Frame {
    std::uint32_t index;
    double t_s;
    Clock::time_point arrival;
  };
  std::vector<Frame> frames;  // read once the I/O threads are joined
  std::atomic<bool> ended{false};
  std::atomic<bool> failed{false};

 private:
  void read() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code error, std::size_t) {
      if (error) {
        self->failed = !self->ended;
        return;
      }
      if (self->ws_.got_binary()) {
        ws::PoseFrame frame;
        if (ws::decode_pose_frame(beast::buffers_to_string(self->buffer_.data()), frame))
          self->frames.push_back({frame.index, frame.t_s, Clock::now()});
      } else if (nlohmann::json::parse(beast::buffers_to_string(self->buffer_.data()))["type"] == "end") {
        self->ended = true;
      }
      self->buffer_.consume(self->buffer_.size());
      if (!self->ended) self->read();
    });
  }
  beast::websocket::stream<beast::tcp_stream> ws_;
  beast::flat_buffer buffer_;
};

// GETs one URL in a loop on a kept-alive connection, recording each latency.
class GetLoop : public std::enable_shared_from_this<GetLoop> {
 public:
  GetLoop(asio::io_context& io, unsigned short port, std::string target, Clock::time_point until)
      : stream_(asio::make_strand(io)), target_(std::move(target)), until_(until) {
    stream_.connect(loopback(port));
  }
  void start() { next(); }
  std::vector<double> latencies_ms;
  int errors = 0;

 private:
  void next() {
    if (Clock::now() >= until_) return;
    request_ = {beast::http::verb::get, target_, 11};
    request_.set(beast::http::field::host, "127.0.0.1");
    request_.keep_alive(true);
    sent_ = Clock::now();
    beast::http::async_write(stream_, request_, [self = shared_from_this()](beast::error_code error, std::size_t) {
      if (error) return void(++self->errors);
      self->response_ = {};
      beast::http::async_read(self->stream_, self->buffer_, self->response_, [self](beast::error_code error2, std::size_t) {
        if (error2 || self->response_.result_int() != 200) return void(++self->errors);
        self->latencies_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - self->sent_).count());
        self->next();
      });
    });
  }
  beast::tcp_stream stream_;
  std::string target_;
  Clock::time_point until_, sent_;
  beast::flat_buffer buffer_;
  beast::http::request<beast::http::empty_body> request_;
  beast::http::response<beast::http::string_body> response_;
};

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t rank = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(values.size())));
  return values[std::min(values.size() - 1, rank == 0 ? 0 : rank - 1)];
}

nlohmann::json summary(const std::vector<double>& values) {
  if (values.empty()) return {{"min", nullptr}, {"mean", nullptr}, {"max", nullptr}};
  return {{"min", *std::min_element(values.begin(), values.end())},
          {"mean", std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size())},
          {"max", *std::max_element(values.begin(), values.end())}};
}

TEST(Load, FiftyStreamsTwentyGetLoopsAndOneStalledClient) {
  ServerProcess server(scratch_dir("load"), {"--workers", "2", "--io-threads", "2"});
  HttpClient http(server.port());
  const std::int64_t cached = http.post("/api/simulations", quick_simulation(0.5, 50.0)).json()["job"];
  ASSERT_EQ(wait_for_job(http, cached)["state"], "done");
  const std::string cached_url = "/api/results/" + std::to_string(cached);
  const std::size_t cached_bytes = http.get(cached_url).body.size();

  const HttpAnswer posted = http.post("/api/simulations", moving_simulation(kDurationS, kSampleRateHz));
  ASSERT_EQ(posted.status, 202) << posted.body;
  const std::int64_t job = posted.json()["job"];

  asio::io_context io;
  std::vector<std::shared_ptr<StreamClient>> streams;
  for (int i = 0; i < kStreamClients; ++i) streams.push_back(std::make_shared<StreamClient>(io, server.port(), job));
  // The stalled client: a tiny receive buffer, the full 1 kHz stream, and it never reads.
  WsClient stalled(server.port(), 4096);
  stalled.send({{"type", "subscribe"}, {"job", job}, {"rate_hz", 1000}});
  const Clock::time_point start = Clock::now();
  std::vector<std::shared_ptr<GetLoop>> gets;
  for (int i = 0; i < kHttpClients; ++i)
    gets.push_back(std::make_shared<GetLoop>(io, server.port(), cached_url, start + std::chrono::duration_cast<Clock::duration>(
                                                                                      std::chrono::duration<double>(kDurationS))));
  for (auto& s : streams) s->start();
  for (auto& g : gets) g->start();
  std::vector<std::thread> threads;
  for (int i = 0; i < 2; ++i) threads.emplace_back([&io] { io.run(); });

  // Meanwhile: when does the server drop the stalled client?
  double stalled_dropped_after_s = -1.0;
  HttpClient monitor(server.port());
  // The job computes its mode before it streams (seconds under sanitizers): the deadline leaves room for that.
  while (Clock::now() - start < std::chrono::duration<double>(kDurationS + 30.0)) {
    if (stalled_dropped_after_s < 0 && monitor.get("/api/health").json()["ws"]["slow_disconnects"].get<int>() >= 1)
      stalled_dropped_after_s = std::chrono::duration<double>(Clock::now() - start).count();
    const bool all_ended = std::all_of(streams.begin(), streams.end(), [](const auto& s) { return s->ended || s->failed; });
    if (all_ended && stalled_dropped_after_s >= 0) break;
    std::this_thread::sleep_for(100ms);
  }
  for (auto& s : streams) s->close();
  for (std::thread& t : threads) t.join();

  // Per client: frames expected from its first to its last (every 1/60 s of simulated time), received, dropped; the
  // delay of each frame is its arrival minus its simulated time, less the smallest such value over all clients (the
  // moment the job started, seen from here).
  double base_s = INFINITY;
  for (const auto& s : streams)
    for (const auto& f : s->frames) base_s = std::min(base_s, std::chrono::duration<double>(f.arrival - start).count() - f.t_s);
  std::vector<double> delays_ms, dropped, received, rates_hz;
  nlohmann::json per_client = nlohmann::json::array();
  for (const auto& s : streams) {
    ASSERT_GE(s->frames.size(), 2u);
    const double span_s = s->frames.back().t_s - s->frames.front().t_s;
    const double expected = std::floor(span_s * kRateHz + 1e-6) + 1.0;
    const double got = static_cast<double>(s->frames.size());
    received.push_back(got);
    dropped.push_back(std::max(0.0, expected - got));
    rates_hz.push_back((got - 1.0) / std::chrono::duration<double>(s->frames.back().arrival - s->frames.front().arrival).count());
    for (const auto& f : s->frames)
      delays_ms.push_back(1000.0 * (std::chrono::duration<double>(f.arrival - start).count() - f.t_s - base_s));
    per_client.push_back({{"received", got}, {"expected", expected}, {"dropped", dropped.back()}, {"ended", s->ended.load()}});
  }
  std::vector<double> get_ms;
  int get_errors = 0;
  for (const auto& g : gets) {
    get_ms.insert(get_ms.end(), g->latencies_ms.begin(), g->latencies_ms.end());
    get_errors += g->errors;
  }
  const nlohmann::json figures = {
      {"machine", {{"hardware_threads", std::thread::hardware_concurrency()}}},
      {"stream", {{"clients", kStreamClients}, {"rate_hz", kRateHz}, {"duration_s", kDurationS}, {"sample_rate_hz", kSampleRateHz},
                  {"frames_received", summary(received)}, {"frames_dropped", summary(dropped)},
                  {"received_rate_hz", summary(rates_hz)},
                  {"frame_delay_ms", {{"p50", percentile(delays_ms, 50)}, {"p99", percentile(delays_ms, 99)},
                                      {"max", percentile(delays_ms, 100)}}},
                  {"per_client", per_client}}},
      {"http", {{"clients", kHttpClients}, {"result_bytes", cached_bytes}, {"requests", get_ms.size()}, {"errors", get_errors},
                {"requests_per_s", static_cast<double>(get_ms.size()) / kDurationS},
                {"latency_ms", {{"p50", percentile(get_ms, 50)}, {"p99", percentile(get_ms, 99)}, {"max", percentile(get_ms, 100)}}}}},
      {"stalled_client", {{"disconnected", stalled_dropped_after_s >= 0},
                          {"after_stream_start_s", stalled_dropped_after_s - base_s}}}};
  std::ofstream(std::filesystem::path(NNM_BUILD_DIR) / "server_load.json") << figures.dump(2) << "\n";
  std::cout << figures.dump(2) << "\n";

  // What holds under any load (drops, rates and delays are figures above, not assertions): every subscriber's frames
  // come in order, no two closer in simulated time than 1 / rate_hz, the latest (within 1 / rate_hz of the stream's
  // end) among them, and the end message last; every GET is answered; the stalled client is dropped.
  for (std::size_t i = 0; i < streams.size(); ++i) {
    const auto& frames = streams[i]->frames;
    EXPECT_TRUE(streams[i]->ended) << "client " << i;
    for (std::size_t k = 1; k < frames.size(); ++k) {
      ASSERT_GT(frames[k].index, frames[k - 1].index) << "client " << i;
      // 1e-6 s: the rounding of t to float32 in the frame.
      ASSERT_GE(frames[k].t_s - frames[k - 1].t_s, 1.0 / kRateHz - 1e-6) << "client " << i << " frame " << frames[k].index;
    }
    EXPECT_GE(frames.back().t_s, kDurationS - 1.0 / kRateHz - 1e-6) << "client " << i;
  }
  EXPECT_EQ(get_errors, 0);
  EXPECT_GT(get_ms.size(), 0u);
  EXPECT_GE(stalled_dropped_after_s, 0.0);
}

}  // namespace
}  // namespace nnm::test
