#pragma once
// Paths to the project's own data and to the optional ../shared fixtures.
#include <filesystem>
#include <string>

namespace nnm::test {

inline std::filesystem::path source_dir() { return NNM_SOURCE_DIR; }
inline std::filesystem::path david_dir() { return source_dir() / "meshes" / "david_arm"; }

// The shared fixture's path, or an empty path when ../shared is absent (callers GTEST_SKIP, saying so).
inline std::filesystem::path shared_fixture(const std::string& relative) {
  const std::filesystem::path path = std::filesystem::path(NNM_SHARED_FIXTURES) / relative;
  return std::filesystem::exists(path) ? path : std::filesystem::path();
}

}  // namespace nnm::test
