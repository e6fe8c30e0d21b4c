#include "tests/server/support/clients.hpp"

#include "tests/server/support/answer_log.hpp"

#include <algorithm>
#include <boost/asio/connect.hpp>
#include <boost/asio/read.hpp>
#include <boost/beast/core/buffers_to_string.hpp>
#include <boost/beast/http/read.hpp>
#include <boost/beast/http/string_body.hpp>
#include <boost/beast/http/write.hpp>
#include <boost/beast/websocket/error.hpp>
#include <cctype>
#include <stdexcept>

namespace nnm::test {
namespace beast = boost::beast;
using tcp = boost::asio::ip::tcp;

namespace {

const tcp::endpoint loopback(unsigned short port) { return {boost::asio::ip::make_address("127.0.0.1"), port}; }

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

HttpAnswer answer_from(beast::http::response<beast::http::string_body>& response) {
  HttpAnswer answer;
  answer.status = static_cast<int>(response.result_int());
  answer.body = std::move(response.body());
  for (const auto& field : response) answer.headers[lower(std::string(field.name_string()))] = std::string(field.value());
  return answer;
}

// Runs the context until `done` or the timeout; false on timeout.
template <class Done>
bool run_until(boost::asio::io_context& io, std::chrono::milliseconds timeout, Done done) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  io.restart();
  while (!done()) {
    const auto left = deadline - std::chrono::steady_clock::now();
    if (left <= std::chrono::steady_clock::duration::zero()) return false;
    if (io.run_one_for(left) == 0 && io.stopped()) io.restart();
  }
  return true;
}

}  // namespace

std::string HttpAnswer::header(const std::string& lower_case_name) const {
  const auto found = headers.find(lower_case_name);
  return found == headers.end() ? "" : found->second;
}

HttpClient::HttpClient(unsigned short port) : port_(port), stream_(io_) {}

void HttpClient::connect() {
  stream_.close();
  stream_.connect(loopback(port_));
  buffer_.clear();
  connected_ = true;
}

HttpAnswer HttpClient::request(beast::http::verb method, const std::string& target, const std::string& body,
                               std::chrono::seconds timeout) {
  for (int attempt = 0; attempt < 2; ++attempt) {
    if (!connected_) connect();
    beast::http::request<beast::http::string_body> request(method, target, 11);
    request.set(beast::http::field::host, "127.0.0.1");
    request.keep_alive(true);
    if (!body.empty() || method == beast::http::verb::post) {
      request.set(beast::http::field::content_type, "application/json");
      request.body() = body;
    }
    request.prepare_payload();
    beast::http::response_parser<beast::http::string_body> parser;
    parser.body_limit(1ull << 32);
    beast::error_code error;
    bool done = false;
    stream_.expires_after(timeout);
    beast::http::async_write(stream_, request, [&](beast::error_code e, std::size_t) {
      if (e) {
        error = e;
        done = true;
        return;
      }
      beast::http::async_read(stream_, buffer_, parser, [&](beast::error_code e2, std::size_t) {
        error = e2;
        done = true;
      });
    });
    if (!run_until(io_, timeout + std::chrono::seconds(1), [&] { return done; })) {
      stream_.close();  // the handlers then run (aborted) before `done` and `error` go out of scope
      run_until(io_, std::chrono::seconds(5), [&] { return done; });
      connected_ = false;
      throw std::runtime_error("HTTP " + target + ": timed out");
    }
    if (error) {
      connected_ = false;
      // A kept-alive connection the server closed meanwhile: once more on a new one.
      if (attempt == 0 && (error == beast::http::error::end_of_stream || error == boost::asio::error::connection_reset ||
                           error == boost::asio::error::broken_pipe))
        continue;
      throw std::runtime_error("HTTP " + target + ": " + error.message());
    }
    beast::http::response<beast::http::string_body> response = parser.release();
    if (!response.keep_alive()) connected_ = false;
    HttpAnswer answer = answer_from(response);
    log_http_answer(std::string(beast::http::to_string(method)), target, answer);
    return answer;
  }
  throw std::runtime_error("HTTP " + target + ": no answer");
}

HttpAnswer HttpClient::raw(const std::string& bytes, RawRead read, std::chrono::seconds timeout) {
  beast::tcp_stream stream(io_);
  stream.connect(loopback(port_));
  beast::flat_buffer buffer;
  beast::http::response_parser<beast::http::string_body> parser;
  if (bytes.rfind("HEAD ", 0) == 0) parser.skip(true);  // its Content-Length is the GET's, no body follows
  beast::error_code read_error;
  std::string after_answer;
  bool closed = false, written = false, done = false;
  stream.expires_after(timeout);
  // Read while writing: the server may answer (413) before it has read everything.
  beast::http::async_read(stream, buffer, parser, [&](beast::error_code e, std::size_t) {
    read_error = e;
    if (e || read == RawRead::one_answer) {
      done = true;
      return;
    }
    boost::asio::async_read(stream, boost::asio::dynamic_buffer(after_answer), [&](beast::error_code e2, std::size_t) {
      closed = e2 == boost::asio::error::eof && buffer.size() == 0 && after_answer.empty();
      done = true;
    });
  });
  boost::asio::async_write(stream, boost::asio::buffer(bytes), [&](beast::error_code, std::size_t) { written = true; });
  const bool answered = run_until(io_, timeout + std::chrono::seconds(1), [&] { return done; });
  stream.close();  // both handlers run before their captures go out of scope
  run_until(io_, std::chrono::seconds(5), [&] { return done && written; });
  if (!answered) throw std::runtime_error("raw HTTP: timed out");
  if (read_error) throw std::runtime_error("raw HTTP: " + read_error.message());
  beast::http::response<beast::http::string_body> response = parser.release();
  HttpAnswer answer = answer_from(response);
  answer.closed = closed;
  const std::string request_line = bytes.substr(0, bytes.find_first_of("\r\n"));
  const std::size_t method_end = request_line.find(' ');
  const std::size_t target_end = request_line.find(' ', method_end == std::string::npos ? 0 : method_end + 1);
  log_http_answer(request_line.substr(0, method_end),
                  method_end == std::string::npos ? "" : request_line.substr(method_end + 1, target_end - method_end - 1),
                  answer);
  return answer;
}

WsClient::WsClient(unsigned short port, int receive_buffer_bytes) : ws_(io_) {
  tcp::socket& socket = beast::get_lowest_layer(ws_).socket();
  socket.open(tcp::v4());
  if (receive_buffer_bytes > 0) socket.set_option(boost::asio::socket_base::receive_buffer_size(receive_buffer_bytes));
  beast::get_lowest_layer(ws_).connect(loopback(port));
  ws_.handshake("127.0.0.1", "/ws");
}

WsClient::~WsClient() {
  beast::error_code ignored;
  beast::get_lowest_layer(ws_).socket().close(ignored);
  io_.restart();
  io_.poll();
}

void WsClient::send(const nlohmann::json& message) { send_raw(message.dump()); }

void WsClient::send_raw(const std::string& text, bool binary) {
  ws_.binary(binary);
  ws_.write(boost::asio::buffer(text));
}

std::optional<WsMessage> WsClient::read(std::chrono::milliseconds timeout) {
  if (closed_) return std::nullopt;
  if (!reading_) {
    reading_ = true;
    read_done_ = false;
    ws_.async_read(buffer_, [this](beast::error_code error, std::size_t) {
      read_error_ = error;
      read_done_ = true;
    });
  }
  if (!run_until(io_, timeout, [this] { return read_done_; })) return std::nullopt;
  reading_ = false;
  if (read_error_) {
    closed_ = true;
    return std::nullopt;
  }
  WsMessage message{ws_.got_binary(), beast::buffers_to_string(buffer_.data())};
  buffer_.consume(buffer_.size());
  log_ws_message(message.binary, message.data);
  return message;
}

std::optional<nlohmann::json> WsClient::read_until_type(const std::string& type, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return std::nullopt;
    const std::optional<WsMessage> message = read(left);
    if (!message) return std::nullopt;
    if (message->binary) continue;
    nlohmann::json json = message->json();
    if (json.value("type", "") == type) return json;
  }
}

}  // namespace nnm::test
