#include "tests/server/support/answer_log.hpp"

#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>

#include "tests/server/support/clients.hpp"

namespace nnm::test {
namespace {

std::mutex log_mutex;

void append(const nlohmann::json& line) {
  static const char* const directory = std::getenv("NNM_API_ANSWERS");
  if (directory == nullptr || *directory == '\0') return;
  const std::lock_guard lock(log_mutex);
  std::filesystem::create_directories(directory);
  std::ofstream(std::string(directory) + "/" + std::to_string(::getpid()) + ".jsonl", std::ios::app)
      << line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
}

template <class T>
T read_le(const std::string& data, std::size_t offset) {
  T value{};
  if (data.size() >= offset + sizeof(T)) std::memcpy(&value, data.data() + offset, sizeof(T));  // x86: little-endian
  return value;
}

}  // namespace

void log_http_answer(const std::string& method, const std::string& target, const HttpAnswer& answer) {
  const std::string content_type = answer.header("content-type");
  nlohmann::json body = nullptr;
  if (content_type.rfind("application/json", 0) == 0 && method != "HEAD")
    body = nlohmann::json::parse(answer.body, nullptr, false);  // a body that is not JSON stays "discarded"
  append({{"http",
           {{"method", method}, {"target", target}, {"status", answer.status}, {"content_type", content_type},
            {"body", body.is_discarded() ? nlohmann::json("<not JSON>") : body},
            {"body_bytes", answer.body.size()}}}});
}

void log_ws_message(bool binary, const std::string& data) {
  if (!binary) {
    const nlohmann::json message = nlohmann::json::parse(data, nullptr, false);
    append({{"ws", message.is_discarded() ? nlohmann::json("<not JSON>") : message}});
    return;
  }
  append({{"ws_frame",
           {{"bytes", data.size()}, {"magic", read_le<std::uint32_t>(data, 0)},
            {"version", read_le<std::uint16_t>(data, 4)}, {"joints", read_le<std::uint16_t>(data, 6)}}}});
}

}  // namespace nnm::test
