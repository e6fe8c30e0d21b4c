#pragma once
// The scratch directories a test process made, removed when it exits (test runs leave nothing behind) unless keep()
// says to leave them for a look (a failed test's stores and logs).
#include <filesystem>
#include <system_error>
#include <vector>

namespace nnm::test {

class ScratchDirs {
 public:
  explicit ScratchDirs(bool (*keep)() = nullptr) : keep_(keep) {}
  ~ScratchDirs() {
    if (keep_ && keep_()) return;
    std::error_code already_gone;
    for (const std::filesystem::path& dir : created_) std::filesystem::remove_all(dir, already_gone);
  }
  ScratchDirs(const ScratchDirs&) = delete;
  ScratchDirs& operator=(const ScratchDirs&) = delete;
  void add(const std::filesystem::path& dir) { created_.push_back(dir); }

 private:
  bool (*keep_)();
  std::vector<std::filesystem::path> created_;
};

}  // namespace nnm::test
