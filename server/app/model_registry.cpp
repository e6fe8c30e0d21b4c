#include "server/app/model_registry.hpp"

#include <algorithm>
#include <fstream>

#include "engine/common/errors.hpp"
#include "server/api/model_json.hpp"
#include "server/api/preset_checks.hpp"
#include "server/http/safe_path.hpp"
#include "server/http/static_files.hpp"
#include "server/store/content_hash.hpp"

namespace nnm::app {
namespace {

bool looks_like_model_file(const std::filesystem::path& path) {
  std::ifstream file(path);
  const nlohmann::json json = nlohmann::json::parse(file, nullptr, false);
  return json.is_object() && json.contains("urdf") && json.contains("joints");
}

// The mesh's key: its path under the model directory without extension, or "" when it lies elsewhere.
std::string mesh_key(const std::filesystem::path& directory, const std::string& mesh_path) {
  std::error_code error;
  const std::filesystem::path canonical = std::filesystem::canonical(mesh_path, error);
  if (error || !http::is_within(directory, canonical)) return "";
  std::filesystem::path relative = canonical.lexically_relative(directory);
  relative.replace_extension();
  return relative.generic_string();
}

// The robot's warnings, its simulation defaults and its presets'; a preset the modes would refuse refuses the model.
std::vector<InputWarning> all_warnings(const Robot& robot) {
  std::vector<InputWarning> warnings = robot.warnings;
  warnings.insert(warnings.end(), robot.simulation_defaults.begin(), robot.simulation_defaults.end());
  const api::PresetCheck presets = api::check_presets(robot);
  if (!presets.errors.empty()) throw presets.errors.front();
  warnings.insert(warnings.end(), presets.warnings.begin(), presets.warnings.end());
  return warnings;
}

ModelEntry make_entry(const std::string& id, const std::filesystem::path& model_file) {
  ModelEntry entry;
  entry.id = id;
  entry.robot = std::make_shared<const Robot>(load_robot(model_file));
  entry.warnings = all_warnings(*entry.robot);
  entry.directory = model_file.parent_path();
  for (const Visual& visual : entry.robot->rigid.visuals) {
    if (visual.shape != Visual::Shape::mesh || visual.mesh_path.empty()) continue;
    const std::string key = mesh_key(entry.directory, visual.mesh_path);
    if (!key.empty()) entry.meshes.emplace(key, std::filesystem::canonical(visual.mesh_path));
  }
  entry.json = api::model_json(*entry.robot, id, [&](const Visual& visual) -> std::optional<std::string> {
    if (visual.shape != Visual::Shape::mesh || visual.mesh_path.empty()) return std::nullopt;
    const std::string key = mesh_key(entry.directory, visual.mesh_path);
    if (key.empty()) return std::nullopt;
    return mesh_url(id, key);
  }, entry.warnings);
  const std::string model_bytes = http::read_file_bytes(model_file).value_or("");
  const std::string urdf_bytes = http::read_file_bytes(entry.robot->urdf_path).value_or("");
  entry.fingerprint = store::content_hash(model_bytes + "\n" + urdf_bytes);
  return entry;
}

}  // namespace

std::string mesh_url(const std::string& model_id, const std::string& mesh) {
  std::string url = "/api/models/" + http::percent_encode_segment(model_id) + "/meshes";
  std::size_t start = 0;
  while (true) {
    const std::size_t slash = mesh.find('/', start);
    url += '/';
    url += http::percent_encode_segment(mesh.substr(start, slash == std::string::npos ? std::string::npos : slash - start));
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  return url + ".glb";
}

ModelRegistry ModelRegistry::scan(const std::filesystem::path& root, std::vector<std::string>& problems) {
  ModelRegistry registry;
  std::error_code error;
  const std::filesystem::path canonical_root = std::filesystem::canonical(root, error);
  if (error) {
    problems.push_back("models directory '" + root.string() + "': " + error.message());
    return registry;
  }
  std::vector<std::filesystem::path> files;
  for (auto it = std::filesystem::recursive_directory_iterator(canonical_root, error);
       !error && it != std::filesystem::recursive_directory_iterator(); it.increment(error)) {
    if (it->path().extension() != ".json") continue;
    const std::filesystem::path canonical = std::filesystem::canonical(it->path(), error);
    if (error || !http::is_within(canonical_root, canonical) || !std::filesystem::is_regular_file(canonical)) {
      error.clear();
      continue;
    }
    files.push_back(canonical);
  }
  std::sort(files.begin(), files.end());
  for (const std::filesystem::path& file : files) {
    if (!looks_like_model_file(file)) continue;
    const std::string id = file.stem().string();
    if (registry.find(id)) {
      problems.push_back("'" + file.string() + "': another model already has the id '" + id + "'");
      continue;
    }
    try {
      registry.entries_.push_back(make_entry(id, file));
    } catch (const std::exception& e) {
      problems.push_back("'" + file.string() + "': " + e.what());
    }
  }
  std::sort(registry.entries_.begin(), registry.entries_.end(), [](const ModelEntry& a, const ModelEntry& b) { return a.id < b.id; });
  return registry;
}

const ModelEntry* ModelRegistry::find(const std::string& id) const {
  for (const ModelEntry& entry : entries_)
    if (entry.id == id) return &entry;
  return nullptr;
}

}  // namespace nnm::app
