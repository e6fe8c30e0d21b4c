#pragma once
// Blocking Boost.Beast clients for the server tests: HTTP/1.1 with keep-alive and a WebSocket, both with timeouts.
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http/verb.hpp>
#include <boost/beast/websocket/stream.hpp>
#include <chrono>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace nnm::test {

struct HttpAnswer {
  int status = 0;
  std::string body;
  std::map<std::string, std::string> headers;  // lower-case names
  bool closed = false;  // RawRead::until_close: the server closed the connection after it, sending nothing more
  nlohmann::json json() const { return nlohmann::json::parse(body); }
  std::string header(const std::string& lower_case_name) const;
};

// How far HttpClient::raw reads: one answer, or on until the server closes the connection.
enum class RawRead { one_answer, until_close };

class HttpClient {
 public:
  explicit HttpClient(unsigned short port);
  // Sends one request on the kept-alive connection (reconnecting if the server closed it); throws on timeout.
  HttpAnswer request(boost::beast::http::verb method, const std::string& target, const std::string& body = "",
                     std::chrono::seconds timeout = std::chrono::seconds(60));
  HttpAnswer get(const std::string& target) { return request(boost::beast::http::verb::get, target); }
  HttpAnswer post(const std::string& target, const nlohmann::json& body) {
    return request(boost::beast::http::verb::post, target, body.dump());
  }
  HttpAnswer del(const std::string& target) { return request(boost::beast::http::verb::delete_, target); }
  // Writes raw bytes on a fresh connection and reads one response (a HEAD request's has no body), then as `read` says.
  HttpAnswer raw(const std::string& bytes, RawRead read = RawRead::one_answer,
                 std::chrono::seconds timeout = std::chrono::seconds(30));

 private:
  void connect();
  unsigned short port_;
  boost::asio::io_context io_;
  boost::beast::tcp_stream stream_;
  boost::beast::flat_buffer buffer_;
  bool connected_ = false;
};

struct WsMessage {
  bool binary = false;
  std::string data;
  nlohmann::json json() const { return nlohmann::json::parse(data); }
};

class WsClient {
 public:
  // Connects to /ws; receive_buffer_bytes > 0 sets a small socket receive buffer first (a client that reads slowly).
  explicit WsClient(unsigned short port, int receive_buffer_bytes = 0);
  ~WsClient();
  void send(const nlohmann::json& message);
  void send_raw(const std::string& text, bool binary = false);
  // The next message, or nullopt after `timeout` (a read stays pending for the next call). Once the connection is
  // closed, nullopt at once and closed() is true.
  std::optional<WsMessage> read(std::chrono::milliseconds timeout);
  // The next text message of that type (skipping others, frames included) within the timeout.
  std::optional<nlohmann::json> read_until_type(const std::string& type, std::chrono::milliseconds timeout);
  bool closed() const { return closed_; }

 private:
  boost::asio::io_context io_;
  boost::beast::websocket::stream<boost::beast::tcp_stream> ws_;
  boost::beast::flat_buffer buffer_;
  bool reading_ = false;
  bool read_done_ = false;
  bool closed_ = false;
  boost::beast::error_code read_error_;
};

}  // namespace nnm::test
