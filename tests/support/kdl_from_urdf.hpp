#pragma once
// An orocos-kdl tree built straight from urdfdom (as kdl_parser does): the independent reference for the dynamics tests.
#include <filesystem>
#include <string>
#include <vector>

#include <kdl/chain.hpp>
#include <kdl/tree.hpp>

namespace nnm::test {

// One KDL segment per URDF link below the root (fixed joints stay separate segments), inertias in the link frames.
struct KdlRobot {
  KDL::Tree tree;
  std::string root_link;
  std::string deepest_link;  // the leaf with the most segments above it (first found on ties)
};

KdlRobot kdl_robot_from_urdf(const std::filesystem::path& urdf_path);
KdlRobot kdl_robot_from_urdf_string(const std::string& urdf_xml);

// The chain root -> tip, or throws.
KDL::Chain kdl_chain(const KdlRobot& robot, const std::string& tip_link);

// Names of the movable joints of a chain, in KDL's joint order.
std::vector<std::string> kdl_joint_names(const KDL::Chain& chain);

}  // namespace nnm::test
