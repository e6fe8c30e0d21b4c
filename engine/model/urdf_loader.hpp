#pragma once
// URDF (urdfdom) -> Model: fixed and locked joints merged into their parent body, meshes resolved.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "engine/common/warnings.hpp"
#include "engine/model/model.hpp"

namespace nnm {

// How a URDF becomes a Model.
struct UrdfOptions {
  // Joints that stay movable, in q order (each after its movable ancestors); empty = every movable joint, depth first.
  std::vector<std::string> dynamic_joints;
  // Values [rad or m] of the other movable joints, which are locked; unlisted ones lock at 0.
  std::map<std::string, double> locked;
  // Directories searched for package://NAME/... as NAME/... (besides the URDF's own directory and its parents).
  std::vector<std::filesystem::path> package_paths;
  Eigen::Vector3d gravity_W = Eigen::Vector3d(0.0, 0.0, -9.81);
};

// Loads a URDF file; throws InputError naming the URDF element on any defect, and for xacro (saying how to expand it).
// Appends to `warnings` each movable joint it locked (and the link it merged into) and each mesh not found (once).
Model load_urdf_file(const std::filesystem::path& urdf_path, const UrdfOptions& options,
                     std::vector<InputWarning>& warnings);
Model load_urdf_file(const std::filesystem::path& urdf_path, const UrdfOptions& options = {});

// Loads URDF text; relative mesh paths resolve against base_dir.
Model load_urdf_string(const std::string& urdf_xml, const std::filesystem::path& base_dir, const UrdfOptions& options,
                       std::vector<InputWarning>& warnings);
Model load_urdf_string(const std::string& urdf_xml, const std::filesystem::path& base_dir,
                       const UrdfOptions& options = {});

}  // namespace nnm
