#include "engine/common/warnings.hpp"

#include <mutex>

namespace nnm {
namespace {
std::mutex& handler_mutex() {
  static std::mutex mutex;
  return mutex;
}
WarningHandler& current_handler() {
  static WarningHandler handler;
  return handler;
}
}  // namespace

WarningHandler set_warning_handler(WarningHandler handler) {
  std::lock_guard lock(handler_mutex());
  std::swap(current_handler(), handler);
  return handler;
}

void warn(const std::string& message) {
  WarningHandler handler;
  {
    std::lock_guard lock(handler_mutex());
    handler = current_handler();
  }
  if (handler) handler(message);
}

}  // namespace nnm
