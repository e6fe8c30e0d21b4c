#include "server/cli/output_file.hpp"

#include <unistd.h>

#include <fstream>

#include "engine/common/errors.hpp"

namespace nnm::cli {

namespace {

namespace fs = std::filesystem;

bool writable(const fs::path& path) { return ::access(path.c_str(), W_OK) == 0; }

void check_directory(const std::string& option, const fs::path& path, const fs::path& directory) {
  std::error_code error;
  if (!fs::exists(directory, error))
    throw InputError(option,
                     "cannot write '" + path.string() + "': directory '" + directory.string() + "' does not exist");
  if (!fs::is_directory(directory, error))
    throw InputError(option, "cannot write '" + path.string() + "': '" + directory.string() + "' is not a directory");
  if (!writable(directory))
    throw InputError(option,
                     "cannot write '" + path.string() + "': directory '" + directory.string() + "' is not writable");
}

fs::path parent_or_current(const fs::path& path) {
  const fs::path parent = path.parent_path();
  return parent.empty() ? fs::path(".") : parent;
}

}  // namespace

void check_writable(const std::string& option, const fs::path& path, bool directory) {
  if (path.empty()) throw InputError(option, "needs a path");
  std::error_code error;
  const bool exists = fs::exists(path, error);
  if (exists && directory) return check_directory(option, path, path);
  if (exists) {
    if (fs::is_directory(path, error))
      throw InputError(option, "cannot write '" + path.string() + "': it is a directory");
    if (!writable(path)) throw InputError(option, "cannot write '" + path.string() + "': not writable");
    return;
  }
  if (!directory) return check_directory(option, path, parent_or_current(path));
  fs::path ancestor = path;  // create_directories makes every missing level below the nearest existing one
  do ancestor = parent_or_current(ancestor);
  while (ancestor != "." && ancestor != ancestor.root_path() && !fs::exists(ancestor, error));
  check_directory(option, path, ancestor);
}

void write_text_file(const std::string& option, const fs::path& path, const std::string& text) {
  std::ofstream file(path);
  if (!file) throw InputError(option, "cannot write '" + path.string() + "'");
  file << text;
  file.close();
  if (!file) throw InputError(option, "writing '" + path.string() + "' failed");
}

}  // namespace nnm::cli
