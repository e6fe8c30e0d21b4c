#pragma once
// Degrees and radians: the API and the model files speak degrees, the engine radians.
#include <numbers>

namespace nnm {

inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;
inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;

}  // namespace nnm
