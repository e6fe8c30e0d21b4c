#pragma once
// A mesh file (OBJ, STL, DAE, ... anything assimp reads) as binary glTF 2.0, coordinates unchanged (the URDF visual's).
#include <filesystem>
#include <stdexcept>
#include <string>

namespace nnm::assets {

// A mesh file assimp cannot read: the model's fault, not the server's. what() names the file.
class UnreadableMesh : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The .glb bytes; throws UnreadableMesh when assimp cannot read the file, std::runtime_error naming it when the
// scene it read cannot be exported.
std::string mesh_file_to_glb(const std::filesystem::path& mesh_path);

}  // namespace nnm::assets
