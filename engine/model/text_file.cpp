#include "engine/model/text_file.hpp"

#include <fstream>
#include <system_error>

#include "engine/common/errors.hpp"

namespace nnm {

std::string read_text_file(const std::filesystem::path& path, const std::string& field, std::uintmax_t max_bytes) {
  const std::string name = "'" + path.string() + "'";
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (!std::filesystem::exists(status))  // not found, or a directory on the way not searchable
    throw InputError(field, "cannot read " + name + ": " + (error ? error.message() : std::string("no such file")));
  if (!std::filesystem::is_regular_file(status))
    throw InputError(field, name + " is not a regular file (a directory, device or pipe)");
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  const std::string limit = std::to_string(max_bytes >> 20) + " MiB";
  if (error) throw InputError(field, "cannot read " + name + ": " + error.message());
  if (size > max_bytes) throw InputError(field, name + " has " + std::to_string(size) + " bytes, over the limit of " + limit);
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError(field, "cannot read " + name);
  std::string text(size + 1, '\0');  // one byte more than the size: a file that grew is refused, not read on
  file.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(file.gcount()));
  if (text.size() > size) throw InputError(field, name + " changed while it was read");
  return text;
}

}  // namespace nnm
