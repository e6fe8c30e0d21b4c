#include "server/http/request_refusal.hpp"

#include <boost/beast/http/error.hpp>
#include <string>

namespace nnm::http {
namespace {
namespace http = boost::beast::http;

api::ApiError malformed(const std::string& what) { return {400, "malformed_request", "malformed request: " + what, ""}; }

api::ApiError body_too_large(std::uint64_t body_limit_bytes) {
  return {413, "too_large", "request body over " + std::to_string(body_limit_bytes) + " bytes", ""};
}

std::string_view first_line(std::string_view buffered) { return buffered.substr(0, buffered.find('\n')); }

// Too large a header: the request line alone (414) or the header fields (431).
api::ApiError header_too_large(bool request_line_parsed, std::uint64_t header_limit_bytes) {
  const std::string limit = std::to_string(header_limit_bytes) + " bytes";
  if (!request_line_parsed) return {414, "target_too_long", "the request line is over " + limit, ""};
  return {431, "header_too_large", "the request header is over " + limit, ""};
}

// Beast reports every start line it cannot take as a bad version: tell a well-formed other version (505) from a bare
// LF line ending or garbage (400).
api::ApiError bad_version(std::string_view buffered) {
  const std::string_view line = first_line(buffered);
  if (line.size() == buffered.size()) return malformed("the request line has no line end");
  if (line.empty() || line.back() != '\r') return malformed("a bare LF line ending (HTTP lines end in CRLF)");
  const std::string_view text = line.substr(0, line.size() - 1);
  const std::size_t space = text.rfind(' ');
  const std::string_view version = space == std::string_view::npos ? text : text.substr(space + 1);
  const auto digit = [](char c) { return c >= '0' && c <= '9'; };
  if (version.size() == 8 && version.substr(0, 5) == "HTTP/" && digit(version[5]) && version[6] == '.' && digit(version[7]))
    return {505, "http_version", std::string(version) + " is not supported (HTTP/1.0 and HTTP/1.1 are)", ""};
  return malformed("bad HTTP version '" + std::string(version.substr(0, 32)) + "'");
}

}  // namespace

std::optional<api::ApiError> refusal_of_read_error(const boost::beast::error_code& error, std::string_view buffered,
                                                   bool request_line_parsed, std::uint64_t header_limit_bytes,
                                                   std::uint64_t body_limit_bytes) {
  if (error.category() != make_error_code(http::error::end_of_stream).category()) return std::nullopt;
  switch (static_cast<http::error>(error.value())) {
    case http::error::end_of_stream: return std::nullopt;
    case http::error::partial_message: return malformed("the connection ended inside the request");
    case http::error::buffer_overflow:
    case http::error::header_limit: return header_too_large(request_line_parsed, header_limit_bytes);
    case http::error::body_limit: return body_too_large(body_limit_bytes);
    case http::error::bad_version: return bad_version(buffered);
    case http::error::bad_line_ending: return malformed("a bad line ending (HTTP lines end in CRLF)");
    case http::error::bad_method: return malformed("a bad method");
    case http::error::bad_target: return malformed("a bad request target");
    case http::error::bad_field: return malformed("a bad header field (a name, then ':')");
    case http::error::bad_value: return malformed("a bad header value (control characters such as NUL are not allowed)");
    case http::error::bad_content_length: return malformed("a bad Content-Length (not one decimal number of bytes, or with chunked)");
    case http::error::bad_transfer_encoding: return malformed("a bad Transfer-Encoding (repeated, or with Content-Length)");
    case http::error::bad_chunk: return malformed("a bad chunk");
    case http::error::bad_chunk_extension: return malformed("a bad chunk extension");
    case http::error::bad_obs_fold: return malformed("a folded header line");
    // Out of memory, or not reported when a whole request is read into a string body: a bug if they are.
    case http::error::bad_alloc:
    case http::error::need_more:
    case http::error::unexpected_body:
    case http::error::need_buffer:
    case http::error::end_of_chunk:
    case http::error::bad_status:
    case http::error::bad_reason:
    case http::error::stale_parser:
    case http::error::short_read: break;
  }
  return api::ApiError{500, "internal", "HTTP parser: " + error.message(), ""};
}

api::ApiError request_timeout_refusal(std::chrono::seconds request_timeout) {
  return {408, "request_timeout",
          "the request did not arrive whole within " + std::to_string(request_timeout.count()) + " s", ""};
}

std::optional<api::ApiError> refusal_of_header(const boost::beast::http::fields& header, bool chunked,
                                               std::optional<std::uint64_t> content_length, std::uint64_t body_limit_bytes) {
  const std::size_t lengths = header.count(http::field::content_length);
  const bool has_transfer_encoding = header.count(http::field::transfer_encoding) > 0;
  if (lengths > 1 || header[http::field::content_length].find(',') != boost::beast::string_view::npos)
    return malformed("Content-Length given more than once");
  if (lengths == 1 && has_transfer_encoding) return malformed("both Content-Length and Transfer-Encoding");
  if (has_transfer_encoding && !chunked) return malformed("a Transfer-Encoding whose last coding is not chunked");
  if (content_length && *content_length > body_limit_bytes) return body_too_large(body_limit_bytes);
  return std::nullopt;
}

}  // namespace nnm::http
