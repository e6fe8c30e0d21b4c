#pragma once
// Engine warnings (a solver that recovered, a clamped value): never printed by the engine, handed to a handler.
// Warnings about an input (a model file) are values instead, kept with what was read so every caller can show them.
#include <functional>
#include <string>

namespace nnm {

using WarningHandler = std::function<void(const std::string& message)>;

// Replaces the process-wide handler; the default discards warnings. Returns the previous one.
WarningHandler set_warning_handler(WarningHandler handler);

// Reports a warning to the current handler.
void warn(const std::string& message);

// Something an input left to a default or got close to a bound: the field concerned (JSON path, URDF element) and
// what was assumed or found. Not an error: the input is used.
struct InputWarning {
  std::string field;
  std::string message;
  bool operator==(const InputWarning&) const = default;
};

}  // namespace nnm
