#pragma once
// One WebSocket client on its own strand: reads JSON control messages (subscribe, unsubscribe, ping), writes from a
// bounded outbox; dropped when it does not answer pings or does not take a waiting message for the stall timeout.
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/websocket/stream.hpp>
#include <chrono>
#include <memory>
#include <optional>
#include <set>
#include <string>

#include "server/http/message.hpp"
#include "server/ws/hub.hpp"
#include "server/ws/outbox.hpp"

namespace nnm::ws {

struct SessionLimits {
  std::size_t max_message_bytes = 64 * 1024;   // larger client messages close the connection (1009)
  std::chrono::seconds ping_timeout{20};       // no data, not even a pong, for this long: dropped
  std::chrono::seconds stall_timeout{5};       // a message waiting this long to be taken by the client: dropped
  std::size_t max_queued_text = 512;           // text messages waiting; beyond, the oldest is dropped
  int socket_send_buffer_bytes = 32 * 1024;    // what a stalled client can absorb before the outbox notices
};

class Session : public HubClient, public std::enable_shared_from_this<Session> {
 public:
  Session(boost::asio::ip::tcp::socket socket, std::shared_ptr<Hub> hub, SessionLimits limits);
  ~Session() override;
  // Completes the upgrade handshake and starts reading.
  void run(http::Request upgrade_request);
  // Thread-safe; queued on the session's strand.
  void send_text(std::shared_ptr<const std::string> message) override;
  void send_frame(std::int64_t job, std::shared_ptr<const std::string> frame) override;

 private:
  void on_accept(boost::beast::error_code error);
  void read();
  void on_read(boost::beast::error_code error, std::size_t bytes);
  void handle_text(const std::string& text);
  void send_error(const std::string& code, const std::string& message, const std::string& field);
  void write_next();
  void on_write(boost::beast::error_code error, std::size_t bytes);
  void watch_stall();
  void close();

  boost::beast::websocket::stream<boost::beast::tcp_stream> ws_;
  boost::beast::flat_buffer buffer_;
  std::shared_ptr<Hub> hub_;
  const SessionLimits limits_;
  Outbox outbox_;
  std::optional<OutMessage> in_flight_;
  std::chrono::steady_clock::time_point in_flight_since_{};
  boost::asio::steady_timer stall_timer_;
  bool open_ = false;
  bool closed_ = false;
};

}  // namespace nnm::ws
