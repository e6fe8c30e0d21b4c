#pragma once
// The dashboard's files from the --web directory; anything outside it (.., symlinks out) is 404.
#include <filesystem>

#include "server/http/router.hpp"

namespace nnm::http {

// A Router fallback serving root/<segments> ("" or a directory -> its index.html) to GET and HEAD; other methods on
// an existing file are 405 (Allow: GET, HEAD), on anything else 404.
Handler static_files_handler(std::filesystem::path root);

// The whole file, or nullopt when it cannot be read.
std::optional<std::string> read_file_bytes(const std::filesystem::path& path);

}  // namespace nnm::http
