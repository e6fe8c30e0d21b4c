#pragma once
// Which requests are refused before routing, and with which answer: what Beast's parser rejects (a malformed start
// line or header, too large a header or body) and headers it accepts but HTTP/1.1 forbids (RFC 9112 6.3).
#include <boost/beast/core/error.hpp>
#include <boost/beast/http/fields.hpp>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string_view>

#include "server/api/errors_json.hpp"

namespace nnm::http {

// The answer to a read that failed with `error`, given the bytes still buffered (they start at the request line while
// it is not parsed) and whether it is, or nullopt when there is no one to answer (the client closed before sending
// anything, the socket failed).
std::optional<api::ApiError> refusal_of_read_error(const boost::beast::error_code& error, std::string_view buffered,
                                                   bool request_line_parsed, std::uint64_t header_limit_bytes,
                                                   std::uint64_t body_limit_bytes);

// The answer to a request begun but not whole when its time ran out (RFC 9110 15.5.9).
api::ApiError request_timeout_refusal(std::chrono::seconds request_timeout);

// The answer to a parsed request header that must not be served: Content-Length repeated or together with
// Transfer-Encoding, a Transfer-Encoding whose last coding is not chunked, a Content-Length over the body limit of the
// request's route (the parser checks a chunked body's chunks as they come). nullopt when the header is fine.
std::optional<api::ApiError> refusal_of_header(const boost::beast::http::fields& header, bool chunked,
                                               std::optional<std::uint64_t> content_length, std::uint64_t body_limit_bytes);

}  // namespace nnm::http
