#include "support/kdl_from_urdf.hpp"

#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <stdexcept>

namespace nnm::test {
namespace {

KDL::Vector to_kdl(const urdf::Vector3& v) { return KDL::Vector(v.x, v.y, v.z); }

KDL::Frame to_kdl(const urdf::Pose& pose) {
  return KDL::Frame(KDL::Rotation::Quaternion(pose.rotation.x, pose.rotation.y, pose.rotation.z, pose.rotation.w),
                    to_kdl(pose.position));
}

KDL::Joint to_kdl(const urdf::Joint& joint) {
  const KDL::Frame X_PJ = to_kdl(joint.parent_to_joint_origin_transform);
  switch (joint.type) {
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS:
      return KDL::Joint(joint.name, X_PJ.p, X_PJ.M * to_kdl(joint.axis), KDL::Joint::RotAxis);
    case urdf::Joint::PRISMATIC:
      return KDL::Joint(joint.name, X_PJ.p, X_PJ.M * to_kdl(joint.axis), KDL::Joint::TransAxis);
    case urdf::Joint::FIXED:
      return KDL::Joint(joint.name, KDL::Joint::Fixed);
    default:
      throw std::runtime_error("joint '" + joint.name + "': type not supported by the KDL reference");
  }
}

// KDL::RigidBodyInertia(m, c, I) takes I about the COM in the link axes, so rotate URDF's inertial frame first.
KDL::RigidBodyInertia to_kdl(const urdf::Inertial* inertial) {
  if (!inertial) return KDL::RigidBodyInertia::Zero();
  const urdf::Pose& X_LC = inertial->origin;
  const Eigen::Matrix3d R_LC =
      Eigen::Quaterniond(X_LC.rotation.w, X_LC.rotation.x, X_LC.rotation.y, X_LC.rotation.z).toRotationMatrix();
  Eigen::Matrix3d I_C;
  I_C << inertial->ixx, inertial->ixy, inertial->ixz, inertial->ixy, inertial->iyy, inertial->iyz, inertial->ixz,
      inertial->iyz, inertial->izz;
  const Eigen::Matrix3d I_L = R_LC * I_C * R_LC.transpose();
  return KDL::RigidBodyInertia(inertial->mass, to_kdl(X_LC.position),
                               KDL::RotationalInertia(I_L(0, 0), I_L(1, 1), I_L(2, 2), I_L(0, 1), I_L(0, 2), I_L(1, 2)));
}

void add_children(const urdf::ModelInterface& urdf, const urdf::Link& link, int depth, KdlRobot& robot, int& deepest) {
  if (link.child_joints.empty() && depth > deepest) {
    deepest = depth;
    robot.deepest_link = link.name;
  }
  for (const urdf::JointSharedPtr& joint : link.child_joints) {
    const urdf::LinkConstSharedPtr child = urdf.getLink(joint->child_link_name);
    // KDL's segment frame is the child link frame, placed by the joint origin and moved by the joint.
    const KDL::Segment segment(child->name, to_kdl(*joint), to_kdl(joint->parent_to_joint_origin_transform),
                               to_kdl(child->inertial.get()));
    if (!robot.tree.addSegment(segment, link.name)) throw std::runtime_error("KDL refused segment " + child->name);
    add_children(urdf, *child, depth + 1, robot, deepest);
  }
}

KdlRobot kdl_robot(const urdf::ModelInterfaceSharedPtr& urdf, const std::string& source) {
  if (!urdf) throw std::runtime_error("urdfdom cannot parse " + source);
  KdlRobot robot{KDL::Tree(urdf->getRoot()->name), urdf->getRoot()->name, urdf->getRoot()->name};
  int deepest = 0;
  add_children(*urdf, *urdf->getRoot(), 0, robot, deepest);
  return robot;
}

}  // namespace

KdlRobot kdl_robot_from_urdf(const std::filesystem::path& urdf_path) {
  return kdl_robot(urdf::parseURDFFile(urdf_path.string()), urdf_path.string());
}

KdlRobot kdl_robot_from_urdf_string(const std::string& urdf_xml) { return kdl_robot(urdf::parseURDF(urdf_xml), "URDF text"); }

KDL::Chain kdl_chain(const KdlRobot& robot, const std::string& tip_link) {
  KDL::Chain chain;
  if (!robot.tree.getChain(robot.root_link, tip_link, chain))
    throw std::runtime_error("no KDL chain " + robot.root_link + " -> " + tip_link);
  return chain;
}

std::vector<std::string> kdl_joint_names(const KDL::Chain& chain) {
  std::vector<std::string> names;
  for (const KDL::Segment& segment : chain.segments)
    if (segment.getJoint().getType() != KDL::Joint::Fixed) names.push_back(segment.getJoint().getName());
  return names;
}

}  // namespace nnm::test
