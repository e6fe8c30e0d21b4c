#include "server/assets/glb_export.hpp"

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <stdexcept>

namespace nnm::assets {

std::string mesh_file_to_glb(const std::filesystem::path& mesh_path) {
  Assimp::Importer importer;
  const unsigned flags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_GenNormals |
                         aiProcess_ValidateDataStructure;
  const aiScene* scene = importer.ReadFile(mesh_path.string(), flags);
  if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE))
    throw UnreadableMesh("cannot read mesh '" + mesh_path.string() + "': " + importer.GetErrorString());
  Assimp::Exporter exporter;
  const aiExportDataBlob* blob = exporter.ExportToBlob(scene, "glb2");
  if (!blob) throw std::runtime_error("cannot export '" + mesh_path.string() + "' as glTF: " + exporter.GetErrorString());
  return std::string(static_cast<const char*>(blob->data), blob->size);
}

}  // namespace nnm::assets
