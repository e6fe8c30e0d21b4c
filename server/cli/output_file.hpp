#pragma once
// The CLI's output paths: checked before a command computes anything, written after.
#include <filesystem>
#include <string>

namespace nnm::cli {

// Throws InputError(option) unless path can be written: an existing file (or device) that is writable, or a new file in
// an existing, writable directory; with directory set, an existing writable directory or one that can be created below
// the nearest existing one. Nothing is created or truncated.
void check_writable(const std::string& option, const std::filesystem::path& path, bool directory);

// Writes text to path (replacing it); InputError(option) when it cannot be opened or written.
void write_text_file(const std::string& option, const std::filesystem::path& path, const std::string& text);

}  // namespace nnm::cli
