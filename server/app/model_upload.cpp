#include "server/app/model_upload.hpp"

#include <algorithm>
#include <fstream>
#include <string_view>

#include "engine/model/json_fields.hpp"
#include "server/api/model_json.hpp"
#include "server/api/preset_checks.hpp"
#include "server/app/api_routes.hpp"
#include "server/app/base64.hpp"
#include "server/http/safe_path.hpp"

namespace nnm::app {
namespace {

using api::ApiException;

const std::string& string_field(const nlohmann::json& object, const std::string& key, const std::string& path) {
  const auto found = object.find(key);
  if (found == object.end()) throw ApiException({400, "missing_field", path + ": missing", path});
  if (!found->is_string()) throw ApiException({400, "wrong_type", path + ": must be a string", path});
  return found->get_ref<const std::string&>();
}

// 1 to max_length characters of allowed, the first not among later_only (no std::regex: gcc 12's ASan build warns
// inside it).
bool plain_name(std::string_view name, std::size_t max_length, std::string_view allowed, std::string_view later_only) {
  const auto is_allowed = [&](char c) { return allowed.find(c) != std::string_view::npos; };
  return !name.empty() && name.size() <= max_length && std::all_of(name.begin(), name.end(), is_allowed) &&
         later_only.find(name.front()) == std::string_view::npos;
}

constexpr std::string_view kIdCharacters = "abcdefghijklmnopqrstuvwxyz0123456789_-";
constexpr std::string_view kFileNameCharacters = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._-";

void check_id(const std::string& id) {
  if (!plain_name(id, 64, kIdCharacters, "_-"))
    throw ApiException({422, "out_of_range", "id: 1 to 64 of a-z, 0-9, '_' and '-', starting with a letter or digit", "id"});
}

// A plain file name ending in .urdf (an uploaded .xacro is expanded by the page first).
void check_urdf_name(const std::string& name) {
  const std::filesystem::path path(name);
  if (path.extension() == ".xacro")
    throw ApiException({422, "out_of_range", "urdf.name: a xacro file; expand it first (the page does, or `xacro " + name +
                                                 " > robot.urdf`)", "urdf.name"});
  if (!plain_name(name, 128, kFileNameCharacters, ".") || path.extension() != ".urdf")
    throw ApiException({422, "out_of_range", "urdf.name: a plain file name ending in .urdf", "urdf.name"});
}

// The uploaded model file with "urdf" naming the stored URDF; "package_paths" would reach outside the folder.
nlohmann::json model_file_json(const nlohmann::json& body, const std::string& urdf_name) {
  const auto model = body.find("model");
  if (model == body.end()) throw ApiException({400, "missing_field", "model: missing", "model"});
  if (!model->is_object()) throw ApiException({400, "wrong_type", "model: must be an object (a model file)", "model"});
  if (model->contains("package_paths"))
    throw ApiException({422, "out_of_range", "model.package_paths: not taken in an upload (meshes come from its zip)",
                        "model.package_paths"});
  nlohmann::json file = *model;
  file["urdf"] = urdf_name;
  return file;
}

void write_file(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write '" + path.string() + "'");
}

// Every mesh a visual found must lie in the folder: package:// is also searched in ROS_PACKAGE_PATH and the parents.
void check_meshes_within(const Robot& robot, const std::filesystem::path& folder, std::vector<InputError>& errors) {
  const std::filesystem::path root = std::filesystem::canonical(folder);
  for (const Visual& visual : robot.rigid.visuals) {
    if (visual.shape != Visual::Shape::mesh || visual.mesh_path.empty()) continue;
    std::error_code error;
    const std::filesystem::path mesh = std::filesystem::canonical(visual.mesh_path, error);
    if (error || !http::is_within(root, mesh))
      errors.emplace_back("urdf", "mesh '" + visual.mesh_uri + "' resolves outside the model's folder; put it in the zip");
  }
}

// check_model_file and the presets' checks, as `nnm validate` runs them, and the mesh containment.
void validate(const std::filesystem::path& model_file) {
  ModelCheck check = check_model_file(model_file);
  if (check.robot) {
    const api::PresetCheck presets = api::check_presets(*check.robot);
    check.errors.insert(check.errors.end(), presets.errors.begin(), presets.errors.end());
    check.warnings.insert(check.warnings.end(), presets.warnings.begin(), presets.warnings.end());
    check_meshes_within(*check.robot, model_file.parent_path(), check.errors);
  }
  if (!check.errors.empty()) throw ModelUploadRejected(std::move(check.errors), std::move(check.warnings));
}

// The model's files in a fresh `staging` folder: the zip's entries, the URDF and the model file <id>.json.
void stage(const nlohmann::json& body, const std::string& id, const std::filesystem::path& staging,
           const ModelUploadLimits& limits) {
  const auto found = body.find("urdf");
  if (found == body.end()) throw ApiException({400, "missing_field", "urdf: missing", "urdf"});
  if (!found->is_object()) throw ApiException({400, "wrong_type", "urdf: must be {\"name\", \"text\"}", "urdf"});
  const nlohmann::json& urdf = *found;
  json_fields::require_keys_within(urdf, "urdf", {"name", "text"});
  const std::string& urdf_name = string_field(urdf, "name", "urdf.name");
  check_urdf_name(urdf_name);
  const std::string& urdf_text = string_field(urdf, "text", "urdf.text");
  if (urdf_text.size() > limits.max_urdf_bytes)
    throw ApiException({413, "too_large", "urdf.text: over " + std::to_string(limits.max_urdf_bytes) + " bytes", "urdf.text"});
  const nlohmann::json model = model_file_json(body, urdf_name);
  std::filesystem::remove_all(staging);
  std::filesystem::create_directories(staging);
  if (body.contains("meshes_zip")) {
    const std::optional<std::string> zip = decode_base64(string_field(body, "meshes_zip", "meshes_zip"));
    if (!zip) throw ApiException({400, "wrong_type", "meshes_zip: must be base64 (a zip file)", "meshes_zip"});
    const std::filesystem::path zip_file = staging.parent_path() / (staging.filename().string() + ".zip");
    write_file(zip_file, *zip);
    try {
      extract_zip(zip_file, staging, limits.zip, {urdf_name, id + ".json"}, "meshes_zip");
    } catch (...) {
      std::filesystem::remove(zip_file);
      throw;
    }
    std::filesystem::remove(zip_file);
  }
  write_file(staging / urdf_name, urdf_text);
  write_file(staging / (id + ".json"), model.dump(2));
}

}  // namespace

ModelUploadRejected::ModelUploadRejected(std::vector<InputError> errors, std::vector<InputWarning> warnings)
    : std::runtime_error(std::to_string(errors.size()) + " problem(s), the first: " + errors.front().what()),
      errors_(std::move(errors)), warnings_(std::move(warnings)) {}

nlohmann::json ModelUploadRejected::body() const {
  nlohmann::json problems = nlohmann::json::array();
  for (const InputError& error : errors_) problems.push_back({{"field", error.field()}, {"message", error.what()}});
  return {{"error", api::error_json({422, "invalid_model", what(), errors_.front().field()})},
          {"problems", problems},
          {"warnings", api::warnings_json(warnings_)}};
}

ModelUploader::ModelUploader(ModelRegistry& registry, std::filesystem::path uploads_root, ModelUploadLimits limits)
    : registry_(registry), uploads_root_(std::move(uploads_root)), limits_(limits) {}

const ModelEntry& ModelUploader::upload(const nlohmann::json& body) {
  json_fields::require_keys_within(body, "", {"id", "urdf", "meshes_zip", "model"});
  const std::string& id = string_field(body, "id", "id");
  check_id(id);
  const std::lock_guard lock(mutex_);
  if (registry_.find(id)) throw ApiException({409, "model_exists", "id: a model '" + id + "' exists already", "id"});
  std::filesystem::create_directories(uploads_root_);
  const std::filesystem::path staging = uploads_root_ / (".staging-" + id);
  const std::filesystem::path folder = uploads_root_ / id;
  try {
    stage(body, id, staging, limits_);
    validate(staging / (id + ".json"));
    std::filesystem::remove_all(folder);  // a folder left by a failed start (its model did not load) is replaced
    std::filesystem::rename(staging, folder);
  } catch (...) {
    std::filesystem::remove_all(staging);
    throw;
  }
  ModelEntry entry = make_model_entry(id, folder / (id + ".json"));
  registry_.add(std::move(entry));
  return *registry_.find(id);
}

void add_model_upload_route(http::Router& router, std::shared_ptr<ModelUploader> uploader) {
  // Work::blocking: it writes files and loads the robot.
  const std::uint64_t max_body_bytes = uploader->limits().max_body_bytes;
  router.add(boost::beast::http::verb::post, "/api/models", [uploader](const http::Request& request, const http::PathParams&) {
    try {
      const ModelEntry& entry = uploader->upload(parse_json_body(request));
      http::Response response = http::json_response(http::Status::created, entry.json);
      response.set(boost::beast::http::field::location, "/api/models/" + http::percent_encode_segment(entry.id));
      return response;
    } catch (const ModelUploadRejected& rejected) {
      return http::json_response(http::Status::unprocessable_entity, rejected.body());
    }
  }, http::Work::blocking, max_body_bytes);
}

}  // namespace nnm::app
