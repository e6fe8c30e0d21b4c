#pragma once
// Constants the tests share, defined once: the test executables are built in unity batches of several files.
#include <limits>
#include <numbers>

namespace nnm::test {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kRad = std::numbers::pi / 180.0;  // one degree [rad]
inline constexpr double kEps = std::numeric_limits<double>::epsilon();

}  // namespace nnm::test
