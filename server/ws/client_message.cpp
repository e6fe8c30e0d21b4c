#include "server/ws/client_message.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

namespace nnm::ws {
namespace {

api::ApiError bad_message(const std::string& code, const std::string& message, const std::string& field) {
  return {400, code, message, field};
}

// The first key of message that is not allowed, as the error it gives.
std::optional<api::ApiError> unknown_key(const nlohmann::json& message, std::initializer_list<std::string_view> allowed) {
  for (const auto& item : message.items())
    if (std::find(allowed.begin(), allowed.end(), item.key()) == allowed.end())
      return bad_message("unknown_field", item.key() + ": unknown key", item.key());
  return std::nullopt;
}

// subscribe may carry rate_hz; both carry job and nothing else.
std::variant<ClientMessage, api::ApiError> job_message(const nlohmann::json& message, ClientMessage::Kind kind) {
  const bool subscribe = kind == ClientMessage::Kind::subscribe;
  if (auto error = subscribe ? unknown_key(message, {"type", "job", "rate_hz"}) : unknown_key(message, {"type", "job"}))
    return *error;
  const auto job = message.find("job");
  if (job == message.end()) return bad_message("missing_field", "job: missing", "job");
  if (!job->is_number_integer() || job->get<std::int64_t>() < 1) return bad_message("wrong_type", "job: a positive integer", "job");
  ClientMessage out{kind, job->get<std::int64_t>(), kDefaultRateHz};
  if (const auto rate = message.find("rate_hz"); rate != message.end()) {
    if (!rate->is_number() || !std::isfinite(rate->get<double>())) return bad_message("wrong_type", "rate_hz: a number", "rate_hz");
    out.rate_hz = rate->get<double>();
    if (out.rate_hz < 1.0 || out.rate_hz > kMaxRateHz) return bad_message("out_of_range", "rate_hz: 1 .. 1000", "rate_hz");
  }
  return out;
}

}  // namespace

std::variant<ClientMessage, api::ApiError> parse_client_message(std::string_view text) {
  const nlohmann::json message = nlohmann::json::parse(text, nullptr, false);
  if (message.is_discarded() || !message.is_object()) return bad_message("malformed_json", "a message is one JSON object", "");
  const auto type = message.find("type");
  if (type == message.end() || !type->is_string()) return bad_message("missing_field", "type: a string is required", "type");
  if (*type == "ping") {
    if (auto error = unknown_key(message, {"type"})) return *error;
    return ClientMessage{ClientMessage::Kind::ping};
  }
  if (*type == "subscribe") return job_message(message, ClientMessage::Kind::subscribe);
  if (*type == "unsubscribe") return job_message(message, ClientMessage::Kind::unsubscribe);
  return bad_message("out_of_range", "type: subscribe, unsubscribe or ping", "type");
}

}  // namespace nnm::ws
