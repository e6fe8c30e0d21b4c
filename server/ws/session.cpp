#include "server/ws/session.hpp"

#include <boost/asio/dispatch.hpp>
#include <boost/asio/post.hpp>
#include <boost/beast/core/buffers_to_string.hpp>
#include <boost/beast/websocket/error.hpp>
#include <cmath>

#include "server/jobs/job_messages.hpp"

namespace nnm::ws {
namespace beast = boost::beast;
namespace websocket = beast::websocket;

namespace {
constexpr double kDefaultRateHz = 60.0;
constexpr double kMaxRateHz = 1000.0;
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
  const nlohmann::json message = nlohmann::json::parse(text, nullptr, false);
  if (message.is_discarded() || !message.is_object()) return send_error("malformed_json", "a message is one JSON object", "");
  const auto type = message.find("type");
  if (type == message.end() || !type->is_string()) return send_error("missing_field", "type: a string is required", "type");
  if (*type == "ping") {
    outbox_.push_text(std::make_shared<const std::string>(R"({"type":"pong"})"));
    return write_next();
  }
  if (*type != "subscribe" && *type != "unsubscribe")
    return send_error("out_of_range", "type: subscribe, unsubscribe or ping", "type");
  for (const auto& item : message.items())
    if (item.key() != "type" && item.key() != "job" && !(item.key() == "rate_hz" && *type == "subscribe"))
      return send_error("unknown_field", item.key() + ": unknown key", item.key());
  const auto job = message.find("job");
  if (job == message.end()) return send_error("missing_field", "job: missing", "job");
  if (!job->is_number_integer() || job->get<std::int64_t>() < 1) return send_error("wrong_type", "job: a positive integer", "job");
  const std::int64_t job_id = job->get<std::int64_t>();
  if (*type == "unsubscribe") return hub_->unsubscribe(this, job_id);
  double rate_hz = kDefaultRateHz;
  if (const auto rate = message.find("rate_hz"); rate != message.end()) {
    if (!rate->is_number() || !std::isfinite(rate->get<double>())) return send_error("wrong_type", "rate_hz: a number", "rate_hz");
    rate_hz = rate->get<double>();
    if (rate_hz < 1.0 || rate_hz > kMaxRateHz) return send_error("out_of_range", "rate_hz: 1 .. 1000", "rate_hz");
  }
  hub_->subscribe(shared_from_this(), job_id, rate_hz);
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
