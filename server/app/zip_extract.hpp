#pragma once
// The mesh zip of an uploaded model unpacked into the model's folder, no entry landing outside it.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace nnm::app {

struct ZipLimits {
  std::size_t max_entries = 4000;
  std::uint64_t max_unpacked_bytes = std::uint64_t{256} << 20;  // counted while inflating, not taken from the headers
};

// Unpacks the zip file at zip_path into `folder` (which exists): directories and regular files only. Throws
// api::ApiException naming the field `field`: 413 too_large past a limit; 422 unsafe_path for an entry that would land
// outside the folder (absolute, a "." or ".." segment, a backslash, an empty segment) or on or below one of `reserved`
// (plain file names in the folder); 422 bad_zip when it is no readable zip, an entry is encrypted, or an entry's path
// cannot be written (a duplicate, a segment too long for the file system).
void extract_zip(const std::filesystem::path& zip_path, const std::filesystem::path& folder, const ZipLimits& limits,
                 const std::vector<std::string>& reserved, const std::string& field);

}  // namespace nnm::app
