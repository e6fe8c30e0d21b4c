#include "server/app/zip_extract.hpp"

#include <unzip.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <memory>

#include "server/api/errors_json.hpp"

namespace nnm::app {
namespace {

api::ApiException bad_zip(const std::string& field, const std::string& what) {
  return api::ApiException({422, "bad_zip", field + ": " + what, field});
}

// Whether an entry name stays below its folder: relative, '/'-separated, no "", "." or ".." segment, no backslash or NUL.
bool is_safe_entry_name(std::string name) {
  if (!name.empty() && name.back() == '/') name.pop_back();  // a directory entry
  if (name.empty() || name.front() == '/' || name.find_first_of(std::string("\\\0", 2)) != std::string::npos) return false;
  std::size_t start = 0;
  while (true) {
    const std::size_t slash = name.find('/', start);
    const std::string segment = name.substr(start, slash == std::string::npos ? std::string::npos : slash - start);
    if (segment.empty() || segment == "." || segment == "..") return false;
    if (slash == std::string::npos) return true;
    start = slash + 1;
  }
}

struct ZipCloser {
  void operator()(void* zip) const { unzClose(zip); }
};

// Writes the current entry to `target`, adding its inflated size to `unpacked_bytes` within the limit.
void write_current_entry(unzFile zip, const std::filesystem::path& target, const ZipLimits& limits,
                         std::uint64_t& unpacked_bytes, const std::string& field, const std::string& name) {
  if (unzOpenCurrentFile(zip) != UNZ_OK) throw bad_zip(field, "entry '" + name + "' cannot be read (encrypted?)");
  std::ofstream out(target, std::ios::binary | std::ios::trunc);
  std::array<char, 65536> buffer{};
  int read = 0;
  while ((read = unzReadCurrentFile(zip, buffer.data(), static_cast<unsigned>(buffer.size()))) > 0) {
    unpacked_bytes += static_cast<std::uint64_t>(read);
    if (unpacked_bytes > limits.max_unpacked_bytes) {
      unzCloseCurrentFile(zip);
      throw api::ApiException({413, "too_large", field + ": unpacks to more than " +
                                                     std::to_string(limits.max_unpacked_bytes) + " bytes", field});
    }
    out.write(buffer.data(), read);
  }
  const bool crc_ok = unzCloseCurrentFile(zip) == UNZ_OK;
  if (read < 0 || !crc_ok) throw bad_zip(field, "entry '" + name + "' is damaged");
  if (!out) throw bad_zip(field, "entry '" + name + "' cannot be written");
}

}  // namespace

void extract_zip(const std::filesystem::path& zip_path, const std::filesystem::path& folder, const ZipLimits& limits,
                 const std::vector<std::string>& reserved, const std::string& field) {
  const std::unique_ptr<void, ZipCloser> zip(unzOpen64(zip_path.c_str()));
  if (!zip) throw bad_zip(field, "not a zip file");
  unz_global_info64 global{};
  if (unzGetGlobalInfo64(zip.get(), &global) != UNZ_OK) throw bad_zip(field, "not a zip file");
  if (global.number_entry > limits.max_entries)
    throw api::ApiException({413, "too_large", field + ": more than " + std::to_string(limits.max_entries) + " entries", field});
  std::uint64_t unpacked_bytes = 0;
  for (int status = unzGoToFirstFile(zip.get()); status != UNZ_END_OF_LIST_OF_FILE; status = unzGoToNextFile(zip.get())) {
    if (status != UNZ_OK) throw bad_zip(field, "its directory is damaged");
    std::array<char, 4096> name_buffer{};
    unz_file_info64 info{};
    if (unzGetCurrentFileInfo64(zip.get(), &info, name_buffer.data(), name_buffer.size() - 1, nullptr, 0, nullptr, 0) != UNZ_OK)
      throw bad_zip(field, "its directory is damaged");
    const std::string name(name_buffer.data(), std::min<std::size_t>(info.size_filename, name_buffer.size() - 1));
    if (!is_safe_entry_name(name) || name.size() != info.size_filename)
      throw api::ApiException({422, "unsafe_path", field + ": entry '" + name + "' would land outside the model's folder", field});
    const std::string first_segment = name.substr(0, name.find('/'));
    if (std::find(reserved.begin(), reserved.end(), first_segment) != reserved.end())
      throw api::ApiException({422, "unsafe_path", field + ": entry '" + name + "' would replace the model's own file '" +
                                                     first_segment + "'", field});
    const std::filesystem::path target = folder / name;
    std::error_code error;
    if (name.back() == '/') {
      std::filesystem::create_directories(target, error);
      if (error) throw bad_zip(field, "entry '" + name + "' cannot be written: " + error.message());
      continue;
    }
    std::filesystem::create_directories(target.parent_path(), error);
    if (error) throw bad_zip(field, "entry '" + name + "' cannot be written: " + error.message());
    if (std::filesystem::symlink_status(target, error).type() != std::filesystem::file_type::not_found)
      throw bad_zip(field, "entry '" + name + "' cannot be written: " + (error ? error.message() : "a duplicate"));
    write_current_entry(zip.get(), target, limits, unpacked_bytes, field, name);
  }
}

}  // namespace nnm::app
