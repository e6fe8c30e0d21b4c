#pragma once
// One HTTP/1.1 connection (keep-alive) on its own strand: read a request, route it, write the answer; hands a
// WebSocket upgrade to the upgrade handler.
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http/parser.hpp>
#include <array>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "server/http/router.hpp"

namespace nnm::http {

struct HttpLimits {
  std::uint64_t body_limit_bytes = 1 << 20;     // larger request bodies are answered 413 (unless the route has its own)
  std::uint32_t header_limit_bytes = 8 << 10;   // a longer request line is answered 414, a larger header 431
  std::chrono::seconds request_timeout{30};     // a request (or the next one on a kept-alive connection) must arrive within
};

// Takes over a connection whose request asks for a WebSocket upgrade at HttpService::websocket_path.
using UpgradeHandler = std::function<void(boost::asio::ip::tcp::socket socket, Request request)>;

// Runs a task on another thread (the blocking pool); false when it cannot (shutting down).
using Offload = std::function<bool(std::function<void()> task)>;

// What every connection shares.
struct HttpService {
  Router router;
  HttpLimits limits;
  Offload offload;  // for Work::blocking routes; without it they run on the I/O thread
  std::string websocket_path = "/ws";
  UpgradeHandler upgrade;
};

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(boost::asio::ip::tcp::socket socket, std::shared_ptr<const HttpService> service);
  void run();

 private:
  void read_request();
  // The request's deadline passed: a request begun is answered 408, an idle connection closed.
  void on_request_timeout(std::uint64_t serial, boost::beast::error_code error);
  void stop_request_timer();
  void on_header(boost::beast::error_code error, std::size_t bytes);
  void on_read(boost::beast::error_code error, std::size_t bytes);
  // Routes the request: at once, or on the blocking pool with the answer posted back to this connection's strand.
  void answer(Request request);
  void respond(bool keep_alive, Response response);
  // Answers a request that cannot be read with its refusal (request_refusal.hpp), or closes when no one listens.
  void refuse_or_close(boost::beast::error_code error);
  void refuse(const api::ApiError& refusal);
  void write(Response response);
  void on_write(bool close, boost::beast::error_code error, std::size_t bytes);
  // After a refusal the client may still be sending: read and discard so it sees the answer, then close.
  void drain_then_close();
  void drain();
  void close();

  boost::beast::tcp_stream stream_;
  boost::beast::flat_buffer buffer_;
  std::shared_ptr<const HttpService> service_;
  std::optional<boost::beast::http::request_parser<boost::beast::http::string_body>> parser_;
  std::optional<Response> response_;  // alive until its write completes
  std::uint64_t body_limit_bytes_ = 0;  // the limit on the current request's body: the route's or HttpLimits'
  bool refused_ = false;               // the request was not read to its end: drain after the answer
  // Our own deadline for reading a request, not the stream's: when that one fires Beast closes the socket, so no 408
  // could be sent. serial tells the current request's timer from an earlier one whose expiry was already queued.
  boost::asio::steady_timer request_timer_;
  std::uint64_t request_serial_ = 0;
  bool reading_request_ = false;
  bool timed_out_ = false;
  std::array<char, 16384> discard_{};
  std::uint64_t discarded_bytes_ = 0;
};

}  // namespace nnm::http
