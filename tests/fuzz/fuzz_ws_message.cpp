// A WebSocket client message (server/ws/client_message): any bytes give a message or a 400 error, never throw.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "server/ws/client_message.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto parsed = nnm::ws::parse_client_message(std::string_view(reinterpret_cast<const char*>(data), size));
  // The session sends the error as JSON: it must serialise.
  if (const auto* error = std::get_if<nnm::api::ApiError>(&parsed)) nnm::api::error_json(*error).dump();
  return 0;
}
