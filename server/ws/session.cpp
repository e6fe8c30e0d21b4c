#include "server/ws/session.hpp"

#include <boost/asio/dispatch.hpp>
#include <boost/asio/post.hpp>
#include <boost/beast/core/buffers_to_string.hpp>
#include <boost/beast/websocket/error.hpp>
#include <variant>

#include "server/ws/client_message.hpp"

#include "server/jobs/job_messages.hpp"

namespace nnm::ws {
namespace beast = boost::beast;
namespace websocket = beast::websocket;

namespace {
constexpr auto kStallCheckInterval = std::chrono::milliseconds(250);
}  // namespace

Session::Session(boost::asio::ip::tcp::socket socket, std::shared_ptr<Hub> hub, SessionLimits limits)
    : ws_(std::move(socket)), hub_(std::move(hub)), limits_(limits), outbox_(limits.max_queued_text),
      stall_timer_(ws_.get_executor()) {
  boost::system::error_code ignored;
  beast::get_lowest_layer(ws_).socket().set_option(boost::asio::socket_base::send_buffer_size(limits_.socket_send_buffer_bytes), ignored);
  hub_->join();
}

Session::~Session() { hub_->leave(this); }

void Session::run(http::Request upgrade_request) {
  websocket::stream_base::timeout timeout = websocket::stream_base::timeout::suggested(beast::role_type::server);
  timeout.idle_timeout = limits_.ping_timeout;
  timeout.keep_alive_pings = true;
  ws_.set_option(timeout);
  ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& response) {
    response.set(beast::http::field::server, "nnmlab");
  }));
  ws_.read_message_max(limits_.max_message_bytes);
  boost::asio::dispatch(ws_.get_executor(), [self = shared_from_this(), request = std::move(upgrade_request)]() mutable {
    self->ws_.async_accept(request, beast::bind_front_handler(&Session::on_accept, self));
  });
}

void Session::on_accept(beast::error_code error) {
  if (error) return close();
  open_ = true;
  watch_stall();
  read();
  write_next();
}

void Session::read() { ws_.async_read(buffer_, beast::bind_front_handler(&Session::on_read, shared_from_this())); }

void Session::on_read(beast::error_code error, std::size_t) {
  if (error) return close();
  if (!ws_.got_text()) {
    send_error("wrong_type", "client messages are JSON text", "");
  } else {
    handle_text(beast::buffers_to_string(buffer_.data()));
  }
  buffer_.consume(buffer_.size());
  read();
}

void Session::send_error(const std::string& code, const std::string& message, const std::string& field) {
  outbox_.push_text(std::make_shared<const std::string>(jobs::error_message({400, code, message, field}).dump()));
  write_next();
}

void Session::handle_text(const std::string& text) {
  const std::variant<ClientMessage, api::ApiError> parsed = parse_client_message(text);
  if (const auto* error = std::get_if<api::ApiError>(&parsed)) return send_error(error->code, error->message, error->field);
  const ClientMessage& message = std::get<ClientMessage>(parsed);
  switch (message.kind) {
    case ClientMessage::Kind::ping:
      outbox_.push_text(std::make_shared<const std::string>(R"({"type":"pong"})"));
      return write_next();
    case ClientMessage::Kind::unsubscribe: return hub_->unsubscribe(this, message.job);
    case ClientMessage::Kind::subscribe: return hub_->subscribe(shared_from_this(), message.job, message.rate_hz);
  }
}

void Session::send_text(std::shared_ptr<const std::string> message) {
  boost::asio::post(ws_.get_executor(), [self = shared_from_this(), message = std::move(message)]() mutable {
    if (self->closed_) return;
    self->outbox_.push_text(std::move(message));
    self->write_next();
  });
}

void Session::send_frame(std::int64_t job, std::shared_ptr<const std::string> frame) {
  boost::asio::post(ws_.get_executor(), [self = shared_from_this(), job, frame = std::move(frame)]() mutable {
    if (self->closed_) return;
    self->outbox_.push_frame(job, std::move(frame));
    self->write_next();
  });
}

void Session::write_next() {
  if (!open_ || closed_ || in_flight_ || outbox_.empty()) return;
  in_flight_ = outbox_.pop();
  in_flight_since_ = std::chrono::steady_clock::now();
  ws_.binary(in_flight_->binary);
  ws_.async_write(boost::asio::buffer(*in_flight_->bytes), beast::bind_front_handler(&Session::on_write, shared_from_this()));
}

void Session::on_write(beast::error_code error, std::size_t) {
  in_flight_.reset();
  if (error) return close();
  write_next();
}

void Session::watch_stall() {
  stall_timer_.expires_after(kStallCheckInterval);
  stall_timer_.async_wait([self = shared_from_this()](beast::error_code error) {
    if (error || self->closed_) return;
    if (self->in_flight_ && std::chrono::steady_clock::now() - self->in_flight_since_ > self->limits_.stall_timeout) {
      self->hub_->count_slow_disconnect();
      return self->close();
    }
    self->watch_stall();
  });
}

void Session::close() {
  if (closed_) return;
  closed_ = true;
  stall_timer_.cancel();
  beast::error_code ignored;
  beast::get_lowest_layer(ws_).socket().shutdown(boost::asio::ip::tcp::socket::shutdown_both, ignored);
  beast::get_lowest_layer(ws_).socket().close(ignored);
}

}  // namespace nnm::ws
