#pragma once
// The highest job id ever handed out, in a small file beside the store, so that ids are never reused even when the
// store itself is damaged, truncated or loses its -wal. Written atomically (a temporary file, fsync, rename, fsync of
// the directory) before the job that takes the id is committed.
#include <cstdint>
#include <filesystem>
#include <optional>

namespace nnm::store {

class IdHighWater {
 public:
  explicit IdHighWater(std::filesystem::path path) : path_(std::move(path)) {}
  const std::filesystem::path& path() const { return path_; }
  bool exists() const { return std::filesystem::exists(path_); }
  // The recorded id; nullopt when the file is missing or does not hold one (a decimal number >= 0 and a newline).
  std::optional<std::int64_t> read() const;
  // Records `id` durably; throws StoreError.
  void write(std::int64_t id) const;

 private:
  std::filesystem::path path_;
};

}  // namespace nnm::store
