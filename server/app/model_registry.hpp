#pragma once
// The models the server offers: every model file (JSON with "urdf" and "joints") below the --models directory,
// loaded once at start; a model's id is its file name without ".json".
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/model/robot.hpp"

namespace nnm::app {

struct ModelEntry {
  std::string id;
  std::shared_ptr<const Robot> robot;
  std::filesystem::path directory;                      // canonical directory of the model file
  std::map<std::string, std::filesystem::path> meshes;  // mesh path under `directory` without extension -> its file
  std::vector<InputWarning> warnings;                   // the robot's, its simulation defaults and its presets'
  nlohmann::json json;                                  // GET /api/models/{id}
  std::string fingerprint;                              // hash of the model file and its URDF: part of every cache key
};

class ModelRegistry {
 public:
  // Loads every model file below root (symlinks leading out of it are skipped); a file that looks like a model but
  // does not load is reported in `problems` and left out.
  static ModelRegistry scan(const std::filesystem::path& root, std::vector<std::string>& problems);
  // nullptr when unknown: ids are looked up, never used as paths.
  const ModelEntry* find(const std::string& id) const;
  const std::vector<ModelEntry>& entries() const { return entries_; }

 private:
  std::vector<ModelEntry> entries_;  // by id
};

// "/api/models/{id}/meshes/{mesh}.glb".
std::string mesh_url(const std::string& model_id, const std::string& mesh);

}  // namespace nnm::app
