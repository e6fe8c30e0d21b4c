#pragma once
// The rigid multibody model: n moving bodies, one per dynamic joint, after fixed and locked joints are merged.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace nnm {

enum class JointKind { revolute, prismatic };

// Mass properties of one body, expressed in the body (link) frame B.
struct BodyInertia {
  double mass_kg = 0.0;
  Eigen::Vector3d p_BoBcm_B = Eigen::Vector3d::Zero();       // centre of mass
  Eigen::Matrix3d I_Bcm_B = Eigen::Matrix3d::Zero();         // rotational inertia about the COM [kg m^2]
};

// One moving body and the joint that moves it relative to its parent.
struct Body {
  std::string joint_name;
  std::string link_name;
  int parent = -1;                                           // index into Model::bodies, -1 = base
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();    // joint frame J in parent body frame P at q = 0
  JointKind kind = JointKind::revolute;
  Eigen::Vector3d axis_J = Eigen::Vector3d::UnitZ();         // unit joint axis in J (= body frame B)
  BodyInertia inertia;                                       // includes every fixed or locked link merged into B
  double lower = 0.0, upper = 0.0;                           // position limits [rad or m]
};

// A named frame rigidly attached to a body (every URDF link has one; the TCP is one too).
struct Frame {
  std::string name;
  int body = -1;                                             // -1 = base
  Eigen::Isometry3d X_BF = Eigen::Isometry3d::Identity();
};

// A visual element of the URDF, attached to a body.
struct Visual {
  std::string link_name;
  int body = -1;
  Eigen::Isometry3d X_BV = Eigen::Isometry3d::Identity();
  enum class Shape { mesh, box, cylinder, sphere } shape = Shape::mesh;
  std::string mesh_uri;                                      // as written in the URDF (Shape::mesh)
  std::string mesh_path;                                     // absolute path it resolves to, empty when not found
  Eigen::Vector3d size = Eigen::Vector3d::Ones();            // mesh scale, box sides, (radius, length, -) or (radius, -, -)
  Eigen::Vector4d rgba = Eigen::Vector4d(0.7, 0.7, 0.7, 1.0);
  // A mesh that was not found is drawn as this box instead: the link's equivalent box of uniform density (its mass and
  // principal moments) at its centre of mass, along its principal axes; a 5 cm cube at the visual for a massless link.
  Eigen::Isometry3d X_BPlaceholder = Eigen::Isometry3d::Identity();
  Eigen::Vector3d placeholder_size_m = Eigen::Vector3d::Zero();
  bool mesh_missing() const { return shape == Shape::mesh && mesh_path.empty(); }
};

// Bodies are in topological order: parent < index for every body.
struct Model {
  std::string name;
  std::vector<Body> bodies;
  std::vector<Frame> frames;
  std::vector<Visual> visuals;
  Eigen::Vector3d gravity_W = Eigen::Vector3d(0.0, 0.0, -9.81);
  int dof() const { return static_cast<int>(bodies.size()); }
  // Index of the frame with this name, or -1.
  int frame_index(const std::string& name) const;
  // Index of the body moved by this joint, or -1.
  int body_index_of_joint(const std::string& joint_name) const;
};

}  // namespace nnm
