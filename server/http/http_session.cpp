#include "server/http/http_session.hpp"

#include <boost/asio/dispatch.hpp>
#include <boost/asio/post.hpp>
#include <boost/beast/http/read.hpp>
#include <boost/beast/http/write.hpp>
#include <boost/beast/websocket/rfc6455.hpp>
#include <limits>

#include "server/http/request_refusal.hpp"
#include "server/http/safe_path.hpp"

namespace nnm::http {
namespace beast = boost::beast;

namespace {
// A refused client gets this long, and this many bytes, to finish sending before the connection closes.
constexpr auto kDrainTimeout = std::chrono::seconds(5);
constexpr std::uint64_t kDrainLimitBytes = 64ull << 20;
}  // namespace

HttpSession::HttpSession(boost::asio::ip::tcp::socket socket, std::shared_ptr<const HttpService> service)
    : stream_(std::move(socket)), service_(std::move(service)), request_timer_(stream_.get_executor()) {}

void HttpSession::run() {
  // The socket's executor is this connection's strand: start there.
  boost::asio::dispatch(stream_.get_executor(), [self = shared_from_this()] { self->read_request(); });
}

void HttpSession::read_request() {
  parser_.emplace();
  parser_->header_limit(service_->limits.header_limit_bytes);
  // The body's limit depends on its route: the parser checks none until the header is read (on_header).
  body_limit_bytes_ = service_->limits.body_limit_bytes;
  parser_->body_limit(std::numeric_limits<std::uint64_t>::max());
  stream_.expires_never();
  reading_request_ = true;
  timed_out_ = false;
  request_timer_.expires_after(service_->limits.request_timeout);
  request_timer_.async_wait(
      beast::bind_front_handler(&HttpSession::on_request_timeout, shared_from_this(), ++request_serial_));
  beast::http::async_read_header(stream_, buffer_, *parser_, beast::bind_front_handler(&HttpSession::on_header, shared_from_this()));
}

void HttpSession::on_request_timeout(std::uint64_t serial, beast::error_code error) {
  if (error || serial != request_serial_ || !reading_request_) return;  // cancelled, or an earlier request's
  timed_out_ = true;
  beast::error_code ignored;
  stream_.socket().cancel(ignored);  // the pending read ends with operation_aborted: refuse_or_close
}

void HttpSession::stop_request_timer() {
  reading_request_ = false;
  request_timer_.cancel();
}

void HttpSession::on_header(beast::error_code error, std::size_t) {
  if (error) return refuse_or_close(error);
  const auto target = parser_->get().target();  // routes, limits and the upgrade see the path alone
  parser_->get().target(origin_form(std::string_view(target.data(), target.size())));
  // The route's own limit (POST /api/models takes a mesh zip), known from the request line before the body is read.
  body_limit_bytes_ = service_->router.body_limit(parser_->get()).value_or(service_->limits.body_limit_bytes);
  const auto content_length = parser_->content_length();
  const std::optional<std::uint64_t> declared = content_length ? std::optional(*content_length) : std::nullopt;
  if (const std::optional<api::ApiError> refusal = refusal_of_header(parser_->get().base(), parser_->chunked(), declared, body_limit_bytes_))
    return refuse(*refusal);
  parser_->body_limit(body_limit_bytes_);
  beast::http::async_read(stream_, buffer_, *parser_, beast::bind_front_handler(&HttpSession::on_read, shared_from_this()));
}

void HttpSession::on_read(beast::error_code error, std::size_t) {
  if (error) return refuse_or_close(error);
  stop_request_timer();
  if (beast::websocket::is_upgrade(parser_->get()) && parser_->get().target() == service_->websocket_path && service_->upgrade)
    return service_->upgrade(stream_.release_socket(), parser_->release());  // the stream's expiry is never here
  answer(parser_->release());
}

void HttpSession::answer(Request request) {
  if (!service_->offload || service_->router.work(request) == Work::quick) {
    Response response = service_->router.handle(request);
    return respond(request.keep_alive(), std::move(response));
  }
  auto shared = std::make_shared<const Request>(std::move(request));
  const bool queued = service_->offload([self = shared_from_this(), shared] {
    auto response = std::make_shared<Response>(self->service_->router.handle(*shared));
    boost::asio::post(self->stream_.get_executor(), [self, shared, response] { self->respond(shared->keep_alive(), std::move(*response)); });
  });
  if (!queued) respond(false, error_response(api::shutting_down_error()));
}

void HttpSession::respond(bool keep_alive, Response response) {
  response.keep_alive(keep_alive);
  // The write's own time limit: a request that waited for the pool has used up some of the read's.
  stream_.expires_after(service_->limits.request_timeout);
  write(std::move(response));
}

void HttpSession::refuse_or_close(beast::error_code error) {
  if (timed_out_) {
    if (!parser_->got_some()) return close();
    return refuse(request_timeout_refusal(service_->limits.request_timeout));
  }
  const auto buffered = buffer_.data();
  const std::string_view bytes(static_cast<const char*>(buffered.data()), buffered.size());
  // The parser sets the method once it has parsed the request line.
  const bool request_line_parsed = !parser_->get().method_string().empty();
  const std::optional<api::ApiError> refusal = refusal_of_read_error(
      error, bytes, request_line_parsed, service_->limits.header_limit_bytes, body_limit_bytes_);
  if (!refusal) return close();
  refuse(*refusal);
}

void HttpSession::refuse(const api::ApiError& refusal) {
  stop_request_timer();
  Response response = error_response(refusal);
  response.keep_alive(false);
  refused_ = true;
  write(std::move(response));
}

void HttpSession::write(Response response) {
  response_ = std::move(response);
  const bool close_after = !response_->keep_alive();
  beast::http::async_write(stream_, *response_, beast::bind_front_handler(&HttpSession::on_write, shared_from_this(), close_after));
}

void HttpSession::on_write(bool close_after, beast::error_code error, std::size_t) {
  response_.reset();
  if (error) return close();
  if (refused_) return drain_then_close();
  if (close_after) return close();
  read_request();
}

void HttpSession::drain_then_close() {
  beast::error_code ignored;
  stream_.socket().shutdown(boost::asio::ip::tcp::socket::shutdown_send, ignored);
  stream_.expires_after(kDrainTimeout);
  drain();
}

void HttpSession::drain() {
  stream_.async_read_some(boost::asio::buffer(discard_), [self = shared_from_this()](beast::error_code error, std::size_t bytes) {
    self->discarded_bytes_ += bytes;
    if (error || self->discarded_bytes_ > kDrainLimitBytes) return self->close();
    self->drain();
  });
}

void HttpSession::close() {
  stop_request_timer();
  beast::error_code ignored;
  stream_.socket().shutdown(boost::asio::ip::tcp::socket::shutdown_both, ignored);
  stream_.socket().close(ignored);
}

}  // namespace nnm::http
