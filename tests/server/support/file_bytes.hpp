#pragma once
// A file's bytes, read and written whole (the tests that damage a store on disk).
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace nnm::test {

inline std::string read_bytes(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
}

inline void write_bytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

}  // namespace nnm::test
