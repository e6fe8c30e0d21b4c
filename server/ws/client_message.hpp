#pragma once
// A WebSocket client's control message (subscribe, unsubscribe, ping) read and checked without a socket, so that the
// session only dispatches and the reader can be fuzzed (tests/fuzz/fuzz_ws_message.cpp).
#include <cstdint>
#include <string_view>
#include <variant>

#include "server/api/errors_json.hpp"

namespace nnm::ws {

inline constexpr double kDefaultRateHz = 60.0;
inline constexpr double kMaxRateHz = 1000.0;

struct ClientMessage {
  enum class Kind { ping, subscribe, unsubscribe } kind = Kind::ping;
  std::int64_t job = 0;                  // positive for subscribe and unsubscribe
  double rate_hz = kDefaultRateHz;       // subscribe: pose frames per simulated second, 1 .. kMaxRateHz
};

// One JSON text message; a 400 ApiError naming the field (malformed_json, missing_field, wrong_type, out_of_range,
// unknown_field) when it is not a valid message. Never throws.
std::variant<ClientMessage, api::ApiError> parse_client_message(std::string_view text);

}  // namespace nnm::ws
