#pragma once
// A mesh file (OBJ, STL, DAE, ... anything assimp reads) as binary glTF 2.0, coordinates unchanged (the URDF visual's).
#include <filesystem>
#include <string>

namespace nnm::assets {

// The .glb bytes; throws std::runtime_error naming the file when assimp cannot read or export it.
std::string mesh_file_to_glb(const std::filesystem::path& mesh_path);

}  // namespace nnm::assets
