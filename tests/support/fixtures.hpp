#pragma once
// Paths to the project's own data and to the optional ../shared fixtures.
#include <unistd.h>

#include <filesystem>
#include <string>

#include "support/scratch_dirs.hpp"

namespace nnm::test {

inline std::filesystem::path source_dir() { return NNM_SOURCE_DIR; }
inline std::filesystem::path david_dir() { return source_dir() / "meshes" / "david_arm"; }

// The shared fixture's path, or an empty path when ../shared is absent (callers GTEST_SKIP, saying so).
inline std::filesystem::path shared_fixture(const std::string& relative) {
  const std::filesystem::path path = std::filesystem::path(NNM_SHARED_FIXTURES) / relative;
  return std::filesystem::exists(path) ? path : std::filesystem::path();
}

// A scratch directory of this test process: ctest runs the tests of one file in parallel processes, which must not
// write each other's files.
inline std::filesystem::path process_scratch_dir(const std::string& name) {
  static ScratchDirs dirs;  // removed when the process exits
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("nnm_test_" + name + "_" + std::to_string(::getpid()));
  if (std::filesystem::create_directories(dir)) dirs.add(dir);
  return dir;
}

}  // namespace nnm::test
