#include "server/store/id_high_water.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>

#include "server/store/sqlite_db.hpp"

namespace nnm::store {
namespace {

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what) {
  throw StoreError("cannot " + what + " '" + path.string() + "': " + std::strerror(errno));
}

void fsync_path(const std::filesystem::path& path, int flags) {
  const int fd = ::open(path.c_str(), flags);
  if (fd < 0) fail(path, "open");
  const bool synced = ::fsync(fd) == 0;
  ::close(fd);
  if (!synced) fail(path, "fsync");
}

}  // namespace

std::optional<std::int64_t> IdHighWater::read() const {
  std::ifstream file(path_, std::ios::binary);
  if (!file) return std::nullopt;
  const std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (text.size() < 2 || text.back() != '\n') return std::nullopt;
  std::int64_t id = -1;
  const char* end = text.data() + text.size() - 1;
  const auto [stop, error] = std::from_chars(text.data(), end, id);
  if (error != std::errc() || stop != end || id < 0) return std::nullopt;
  return id;
}

void IdHighWater::write(std::int64_t id) const {
  const std::filesystem::path temporary = path_.string() + ".tmp";
  const std::string text = std::to_string(id) + "\n";
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail(temporary, "create");
  const bool written = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size()) && ::fsync(fd) == 0;
  ::close(fd);
  if (!written) fail(temporary, "write");
  if (::rename(temporary.c_str(), path_.c_str()) != 0) fail(path_, "replace");
  // The rename itself is durable only once the directory is synced.
  fsync_path(path_.parent_path().empty() ? std::filesystem::path(".") : path_.parent_path(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
}

}  // namespace nnm::store
