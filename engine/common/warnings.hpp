#pragma once
// Engine warnings (a solver that recovered, a clamped value): never printed by the engine, handed to a handler.
#include <functional>
#include <string>

namespace nnm {

using WarningHandler = std::function<void(const std::string& message)>;

// Replaces the process-wide handler; the default discards warnings. Returns the previous one.
WarningHandler set_warning_handler(WarningHandler handler);

// Reports a warning to the current handler.
void warn(const std::string& message);

}  // namespace nnm
