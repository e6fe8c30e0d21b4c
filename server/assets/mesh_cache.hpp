#pragma once
// Meshes converted to .glb once: kept in memory and under the data directory, keyed by the source file's path,
// size and modification time (an edited mesh is converted again).
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>

namespace nnm::assets {

class MeshCache {
 public:
  // disk_dir: where converted files are kept across restarts (created when missing).
  explicit MeshCache(std::filesystem::path disk_dir);
  // The .glb of a mesh file (an existing, already validated path); throws UnreadableMesh (glb_export.hpp) when assimp
  // cannot read it, std::runtime_error when it cannot convert otherwise.
  // `was_cached` tells whether this call converted nothing.
  std::shared_ptr<const std::string> glb(const std::filesystem::path& mesh_path, bool* was_cached = nullptr);

 private:
  std::filesystem::path disk_dir_;
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const std::string>> memory_;  // by cache key
};

}  // namespace nnm::assets
