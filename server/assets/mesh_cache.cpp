#include "server/assets/mesh_cache.hpp"

#include <atomic>
#include <fstream>
#include <iterator>

#include "server/assets/glb_export.hpp"
#include "server/store/content_hash.hpp"

namespace nnm::assets {
namespace {

// The source's identity: a changed file gets a new key.
std::string cache_key(const std::filesystem::path& mesh_path) {
  const auto size = std::filesystem::file_size(mesh_path);
  const auto modified = std::filesystem::last_write_time(mesh_path).time_since_epoch().count();
  return mesh_path.stem().string() + "-" +
         store::content_hash(mesh_path.string() + "\n" + std::to_string(size) + "\n" + std::to_string(modified));
}

}  // namespace

MeshCache::MeshCache(std::filesystem::path disk_dir) : disk_dir_(std::move(disk_dir)) {
  std::filesystem::create_directories(disk_dir_);
}

std::shared_ptr<const std::string> MeshCache::glb(const std::filesystem::path& mesh_path, bool* was_cached) {
  const std::string key = cache_key(mesh_path);
  if (was_cached) *was_cached = true;
  {
    std::lock_guard lock(mutex_);
    if (const auto found = memory_.find(key); found != memory_.end()) return found->second;
  }
  const std::filesystem::path disk_file = disk_dir_ / (key + ".glb");
  std::shared_ptr<const std::string> bytes;
  if (std::ifstream file(disk_file, std::ios::binary); file) {
    bytes = std::make_shared<const std::string>(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>());
  } else {
    if (was_cached) *was_cached = false;
    bytes = std::make_shared<const std::string>(mesh_file_to_glb(mesh_path));
    // Write beside, then rename: a crash never leaves a truncated cache file.
    static std::atomic<unsigned> writes{0};
    const std::filesystem::path partial = disk_file.string() + "." + std::to_string(++writes) + ".partial";
    if (std::ofstream out(partial, std::ios::binary); out.write(bytes->data(), static_cast<std::streamsize>(bytes->size()))) {
      out.close();
      std::error_code ignored;
      std::filesystem::rename(partial, disk_file, ignored);
    }
  }
  std::lock_guard lock(mutex_);
  return memory_.emplace(key, bytes).first->second;
}

}  // namespace nnm::assets
