#pragma once
// POST /api/models: a new robot from the dashboard (a URDF, optionally a zip of its meshes, and a model file), checked
// as `nnm validate` checks one, stored under --data (DATA/models/<id>/) and registered at once (and at every start,
// ModelRegistry::scan_uploads).
#include <filesystem>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>

#include "server/app/model_registry.hpp"
#include "server/app/zip_extract.hpp"
#include "server/http/router.hpp"

namespace nnm::app {

struct ModelUploadLimits {
  // The route's request body, read whole (the other routes keep HttpLimits' 1 MiB): a URDF, a model file and the base64
  // of a mesh zip (4/3 of its size: 48 MiB takes a 36 MiB zip). nnm serve --max-upload.
  std::uint64_t max_body_bytes = std::uint64_t{48} << 20;
  std::size_t max_urdf_bytes = std::size_t{4} << 20;
  ZipLimits zip;
};

class ModelUploader {
 public:
  ModelUploader(ModelRegistry& registry, std::filesystem::path uploads_root, ModelUploadLimits limits = {});
  // Stores and registers the model the body describes and returns its entry; throws api::ApiException: 400 for a
  // malformed body (InputError for an unknown key), 409 model_exists, 413 too_large, 422 unsafe_path / bad_zip, 422 invalid_model with every problem
  // (ModelUploadRejected).
  const ModelEntry& upload(const nlohmann::json& body);
  const ModelUploadLimits& limits() const { return limits_; }

 private:
  ModelRegistry& registry_;
  std::filesystem::path uploads_root_;
  ModelUploadLimits limits_;
  std::mutex mutex_;  // one upload at a time: the id check, the folder's rename and the registration go together
};

// Thrown for a model that does not validate: every error and warning, as `nnm validate` lists them.
class ModelUploadRejected : public std::runtime_error {
 public:
  ModelUploadRejected(std::vector<InputError> errors, std::vector<InputWarning> warnings);
  // 422 {"error": {"code": "invalid_model", "message", "field"}, "problems": [{"field", "message"}], "warnings": [...]}
  // (docs/openapi.json: the Error body with its optional problems and warnings).
  nlohmann::json body() const;

 private:
  std::vector<InputError> errors_;
  std::vector<InputWarning> warnings_;
};

void add_model_upload_route(http::Router& router, std::shared_ptr<ModelUploader> uploader);

}  // namespace nnm::app
