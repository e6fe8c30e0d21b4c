#pragma once
// The one reader of the text files a user names (model file, its URDF, a CLI scenario): bounded, regular files only.
#include <cstdint>
#include <filesystem>
#include <string>

namespace nnm {

constexpr std::uintmax_t kMaxModelFileBytes = std::uintmax_t{1} << 20;  // as a REST request body
constexpr std::uintmax_t kMaxUrdfFileBytes = std::uintmax_t{4} << 20;   // as an uploaded model's URDF
constexpr std::uintmax_t kMaxScenarioFileBytes = std::uintmax_t{1} << 20;  // as a REST request body

// The whole text of `path`; InputError(field) unless it is a regular file (not a directory, device or FIFO, which
// could block or never end) of at most max_bytes.
std::string read_text_file(const std::filesystem::path& path, const std::string& field, std::uintmax_t max_bytes);

}  // namespace nnm
