#include "engine/model/urdf_loader.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <limits>
#include <mutex>
#include <set>

#include "engine/common/errors.hpp"
#include "engine/common/number_text.hpp"
#include "engine/model/inertia_merge.hpp"
#include "engine/model/placeholder_box.hpp"
#include "engine/model/text_file.hpp"
#include "engine/model/urdf_numbers.hpp"
#include "engine/model/xacro_check.hpp"

namespace nnm {
namespace {

// Collects urdfdom's console messages so that a parse failure can say why, and nothing reaches stderr.
class CollectingOutput : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages_ += (messages_.empty() ? "" : "; ") + text;
  }
  const std::string& messages() const { return messages_; }

 private:
  std::string messages_;
};

urdf::ModelInterfaceSharedPtr parse_urdf(const std::string& xml) {
  static std::mutex console_mutex;  // console_bridge's handler is process-wide
  std::lock_guard lock(console_mutex);
  CollectingOutput output;
  console_bridge::useOutputHandler(&output);
  urdf::ModelInterfaceSharedPtr parsed = urdf::parseURDF(xml);
  console_bridge::restorePreviousOutputHandler();
  if (!parsed) throw InputError("urdf", "cannot parse URDF: " + (output.messages().empty() ? "malformed XML" : output.messages()));
  return parsed;
}

// A finite pose as an isometry; InputError(field) for a non-finite position or a zero or non-finite rotation.
Eigen::Isometry3d to_isometry(const urdf::Pose& pose, const std::string& field) {
  const Eigen::Quaterniond rotation(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  const Eigen::Vector3d position(pose.position.x, pose.position.y, pose.position.z);
  if (!position.allFinite() || !rotation.coeffs().allFinite() || !(rotation.norm() > 0.0))
    throw InputError(field, "origin must be finite");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = rotation.normalized().toRotationMatrix();
  X.translation() = position;
  return X;
}

Eigen::Vector3d to_vector(const urdf::Vector3& v) { return Eigen::Vector3d(v.x, v.y, v.z); }

bool is_movable(const urdf::Joint& joint) {
  return joint.type == urdf::Joint::REVOLUTE || joint.type == urdf::Joint::CONTINUOUS ||
         joint.type == urdf::Joint::PRISMATIC;
}

// The unit axis of a movable joint; InputError naming the joint for a zero or non-finite one.
Eigen::Vector3d joint_axis(const urdf::Joint& joint) {
  const Eigen::Vector3d axis = to_vector(joint.axis);
  if (!axis.allFinite() || !(axis.stableNorm() > 0.0))
    throw InputError("joint '" + joint.name + "' axis", "axis must be a non-zero finite vector");
  return axis.stableNormalized();  // norm() overflows for 1e300 and normalized() then gives 0
}

// Rigid motion of a 1-DOF joint at position value, in its joint frame.
Eigen::Isometry3d joint_motion(const urdf::Joint& joint, double value) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d axis = joint_axis(joint);
  if (joint.type == urdf::Joint::PRISMATIC)
    X.translation() = value * axis;
  else
    X.linear() = Eigen::AngleAxisd(value, axis).toRotationMatrix();
  return X;
}

// A link's own inertial element in its link frame, validated; zero for a link without one or with mass and inertia 0.
BodyInertia link_inertia(const urdf::Link& link) {
  if (!link.inertial) return BodyInertia{};
  const urdf::Inertial& in = *link.inertial;
  BodyInertia inertia_C;  // in the inertial frame C, then moved to the link frame
  inertia_C.mass_kg = in.mass;
  inertia_C.I_Bcm_B << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  if (inertia_C.mass_kg == 0.0 && inertia_C.I_Bcm_B.isZero(0.0)) return BodyInertia{};
  const std::string field = "link '" + link.name + "' inertial";
  validate_inertia(inertia_C, field);
  return transform_inertia(inertia_C, to_isometry(in.origin, field));
}

bool has_mesh_at(const std::filesystem::path& candidate) { return std::filesystem::is_regular_file(candidate); }

// package://NAME/REST, file:///ABS or a relative path -> an existing file, or empty.
std::string resolve_mesh(const std::string& uri, const std::filesystem::path& base_dir,
                         const std::vector<std::filesystem::path>& package_paths) {
  namespace fs = std::filesystem;
  const std::string package_prefix = "package://", file_prefix = "file://";
  if (uri.rfind(package_prefix, 0) == 0) {
    const std::string rest = uri.substr(package_prefix.size());
    const std::size_t slash = rest.find('/');
    if (slash == std::string::npos) return {};
    const std::string package = rest.substr(0, slash);
    const fs::path inside = rest.substr(slash + 1);
    std::vector<fs::path> roots = package_paths;
    for (fs::path dir = fs::absolute(base_dir); !dir.empty(); dir = dir.parent_path()) {
      roots.push_back(dir);
      if (dir == dir.parent_path()) break;
    }
    for (const fs::path& root : roots) {
      if (root.filename() == package && has_mesh_at(root / inside)) return fs::canonical(root / inside).string();
      if (has_mesh_at(root / package / inside)) return fs::canonical(root / package / inside).string();
    }
    return {};
  }
  fs::path path = uri.rfind(file_prefix, 0) == 0 ? fs::path(uri.substr(file_prefix.size())) : fs::path(uri);
  if (path.is_relative()) path = base_dir / path;
  return has_mesh_at(path) ? fs::canonical(path).string() : std::string();
}

Visual make_visual(const urdf::Visual& visual, const std::string& link_name, int body, const Eigen::Isometry3d& X_BL,
                   const std::filesystem::path& base_dir, const UrdfOptions& options) {
  Visual out;
  out.link_name = link_name;
  out.body = body;
  out.X_BV = X_BL * to_isometry(visual.origin, "link '" + link_name + "' visual");
  if (visual.material) {
    const urdf::Color& c = visual.material->color;
    out.rgba = Eigen::Vector4d(c.r, c.g, c.b, c.a);
  }
  const urdf::Geometry& geometry = *visual.geometry;
  switch (geometry.type) {
    case urdf::Geometry::MESH: {
      const auto& mesh = static_cast<const urdf::Mesh&>(geometry);
      out.shape = Visual::Shape::mesh;
      out.mesh_uri = mesh.filename;
      out.mesh_path = resolve_mesh(mesh.filename, base_dir, options.package_paths);
      out.size = to_vector(mesh.scale);
      break;
    }
    case urdf::Geometry::BOX:
      out.shape = Visual::Shape::box;
      out.size = to_vector(static_cast<const urdf::Box&>(geometry).dim);
      break;
    case urdf::Geometry::CYLINDER: {
      const auto& cylinder = static_cast<const urdf::Cylinder&>(geometry);
      out.shape = Visual::Shape::cylinder;
      out.size = Eigen::Vector3d(cylinder.radius, cylinder.length, 0.0);
      break;
    }
    case urdf::Geometry::SPHERE:
      out.shape = Visual::Shape::sphere;
      out.size = Eigen::Vector3d(static_cast<const urdf::Sphere&>(geometry).radius, 0.0, 0.0);
      break;
  }
  return out;
}

// Depth-first walk that turns links into bodies, merging every link not moved by a dynamic joint into its parent.
class ModelBuilder {
 public:
  ModelBuilder(const urdf::ModelInterface& urdf, const std::filesystem::path& base_dir, const UrdfOptions& options,
               std::vector<InputWarning>& warnings)
      : urdf_(urdf), base_dir_(base_dir), options_(options), warnings_(warnings) {
    dynamic_.insert(options.dynamic_joints.begin(), options.dynamic_joints.end());
  }

  Model build() {
    check_joint_names();
    model_.name = urdf_.getName();
    model_.gravity_W = options_.gravity_W;
    const urdf::LinkConstSharedPtr root = urdf_.getRoot();
    if (!root) throw InputError("urdf", "no root link");
    visit(*root, -1, Eigen::Isometry3d::Identity());
    check_tree(root->name);
    check_masses();
    if (!options_.dynamic_joints.empty()) reorder_bodies();
    return std::move(model_);
  }

 private:
  void check_joint_names() const {
    std::set<std::string> seen;
    for (std::size_t i = 0; i < options_.dynamic_joints.size(); ++i) {
      const std::string& name = options_.dynamic_joints[i];
      const std::string field = "joints[" + std::to_string(i) + "]";
      const urdf::JointConstSharedPtr joint = urdf_.getJoint(name);
      if (!joint) throw InputError(field, "no joint named '" + name + "' in the URDF");
      if (!is_movable(*joint)) throw InputError(field, "joint '" + name + "' is not revolute, continuous or prismatic");
      if (!seen.insert(name).second) throw InputError(field, "joint '" + name + "' is listed twice");
    }
    for (const auto& [name, value] : options_.locked) {
      const urdf::JointConstSharedPtr joint = urdf_.getJoint(name);
      if (!joint) throw InputError("locked." + name, "no joint named '" + name + "' in the URDF");
      if (!is_movable(*joint)) throw InputError("locked." + name, "joint '" + name + "' is not movable");
      if (dynamic_.count(name)) throw InputError("locked." + name, "joint '" + name + "' is also an elastic joint");
      if (!std::isfinite(value)) throw InputError("locked." + name, "value must be finite");
      check_locked_within_limits(*joint, value);
    }
  }

  // A locked joint's value lies within its URDF limits, as a preset's equilibrium must.
  static void check_locked_within_limits(const urdf::Joint& joint, double value) {
    if (joint.type == urdf::Joint::CONTINUOUS || !joint.limits) return;
    const double lower = joint.limits->lower, upper = joint.limits->upper;
    if (value >= lower && value <= upper) return;
    const std::string unit = joint.type == urdf::Joint::PRISMATIC ? " m" : " rad";
    throw InputError("locked." + joint.name, given_number_text(value) + unit + " is outside joint '" + joint.name +
                                                 "''s limits " + number_text(lower) + " .. " + number_text(upper) + unit);
  }

  // Every link and listed joint was reached from the root: urdfdom leaves a cycle or a second tree unconnected.
  void check_tree(const std::string& root) const {
    for (std::size_t i = 0; i < options_.dynamic_joints.size(); ++i)
      if (model_.body_index_of_joint(options_.dynamic_joints[i]) < 0)
        throw InputError("joints[" + std::to_string(i) + "]",
                         "joint '" + options_.dynamic_joints[i] + "' is not reachable from the root link '" + root +
                             "' (a cycle or a part of the URDF not connected to the root)");
    for (const auto& [name, link] : urdf_.links_)
      if (!visited_.count(name))
        throw InputError("link '" + name + "'", "not reachable from the root link '" + root +
                                                    "' (a cycle or a part of the URDF not connected to the root)");
  }

  // A body that carries no mass, not even through its children, makes the mass matrix singular.
  void check_masses() const {
    std::vector<double> subtree_mass_kg(model_.bodies.size(), 0.0);
    for (std::size_t i = model_.bodies.size(); i-- > 0;) {  // children come after their parents
      subtree_mass_kg[i] += model_.bodies[i].inertia.mass_kg;
      if (model_.bodies[i].parent >= 0) subtree_mass_kg[model_.bodies[i].parent] += subtree_mass_kg[i];
    }
    for (std::size_t i = 0; i < model_.bodies.size(); ++i)
      if (!(subtree_mass_kg[i] > 0.0))
        throw InputError("joint '" + model_.bodies[i].joint_name + "'",
                         "moves no mass (its link and every link after it have no inertial): a singular mass matrix");
  }

  bool is_dynamic(const urdf::Joint& joint) const {
    if (!is_movable(joint)) return false;
    return options_.dynamic_joints.empty() ? !options_.locked.count(joint.name) : dynamic_.count(joint.name) > 0;
  }

  // Adds `link`, rigidly attached to `body` at X_BL, and its subtree.
  void visit(const urdf::Link& link, int body, const Eigen::Isometry3d& X_BL) {
    if (!visited_.insert(link.name).second) throw InputError("link '" + link.name + "'", "reached twice: a cycle");
    model_.frames.push_back(Frame{link.name, body, X_BL});
    const BodyInertia inertia_L = link_inertia(link);
    if (body >= 0 && inertia_L.mass_kg > 0.0) {
      BodyInertia& target = model_.bodies[body].inertia;
      target = combine_inertia(target, transform_inertia(inertia_L, X_BL));
    }
    for (const urdf::VisualSharedPtr& visual : link.visual_array)
      if (visual && visual->geometry) add_visual(*visual, link.name, body, X_BL, inertia_L);
    for (const urdf::JointSharedPtr& joint : link.child_joints) {
      const urdf::LinkConstSharedPtr child = urdf_.getLink(joint->child_link_name);
      if (!child) throw InputError("joint '" + joint->name + "'", "no child link '" + joint->child_link_name + "'");
      const Eigen::Isometry3d X_BJ = X_BL * to_isometry(joint->parent_to_joint_origin_transform, "joint '" + joint->name + "'");
      if (joint->type == urdf::Joint::FLOATING || joint->type == urdf::Joint::PLANAR || joint->type == urdf::Joint::UNKNOWN)
        throw InputError("joint '" + joint->name + "'", "floating, planar and unknown joints are not supported");
      if (is_dynamic(*joint)) {
        model_.bodies.push_back(make_body(*joint, body, X_BJ));
        visit(*child, static_cast<int>(model_.bodies.size()) - 1, Eigen::Isometry3d::Identity());
      } else {
        const auto locked = options_.locked.find(joint->name);
        const double value = locked == options_.locked.end() ? 0.0 : locked->second;
        if (is_movable(*joint)) warn_locked(*joint, locked != options_.locked.end(), value, body, link.name);
        visit(*child, body, is_movable(*joint) ? X_BJ * joint_motion(*joint, value) : X_BJ);
      }
    }
  }

  // Says which movable joint was locked and the body its link was merged into (the root for body -1).
  void warn_locked(const urdf::Joint& joint, bool listed, double value, int body, const std::string& parent_link) {
    const std::string into = body >= 0 ? model_.bodies[body].link_name : urdf_.getRoot()->name;
    const std::string at = number_text(value) + (joint.type == urdf::Joint::PRISMATIC ? " m" : " rad");
    warnings_.push_back(
        {listed ? "locked." + joint.name : "joints",
         "joint '" + joint.name + "' is " + (listed ? "locked at " + at : "in neither joints nor locked: locked at 0") +
             ", its link '" + joint.child_link_name + "' merged into '" + into + "'" +
             (into == parent_link ? "" : " (through '" + parent_link + "')")});
  }

  void add_visual(const urdf::Visual& visual, const std::string& link_name, int body, const Eigen::Isometry3d& X_BL,
                  const BodyInertia& inertia_L) {
    Visual out = make_visual(visual, link_name, body, X_BL, base_dir_, options_);
    if (out.mesh_missing()) {
      set_placeholder_box(out, inertia_L, X_BL);
      if (warned_meshes_.insert(out.mesh_uri).second)
        warnings_.push_back({"link '" + link_name + "' visual",
                             "mesh '" + out.mesh_uri + "' not found (" + search_note(out.mesh_uri) +
                                 "): drawn as a box from the link's inertia"});
    }
    model_.visuals.push_back(std::move(out));
  }

  // Where the mesh was looked for, without server paths (the note reaches REST answers too).
  static std::string search_note(const std::string& uri) {
    if (uri.rfind("package://", 0) != 0) return "relative to the URDF's directory";
    return "searched package_paths, ROS_PACKAGE_PATH, the model file's and the URDF's directories and their parents";
  }


  Body make_body(const urdf::Joint& joint, int parent, const Eigen::Isometry3d& X_PJ) const {
    Body body;
    body.joint_name = joint.name;
    body.link_name = joint.child_link_name;
    body.parent = parent;
    body.X_PJ = X_PJ;
    body.kind = joint.type == urdf::Joint::PRISMATIC ? JointKind::prismatic : JointKind::revolute;
    body.axis_J = joint_axis(joint);
    const double inf = std::numeric_limits<double>::infinity();
    body.lower = -inf;
    body.upper = inf;
    if (joint.type != urdf::Joint::CONTINUOUS && joint.limits) {
      body.lower = joint.limits->lower;
      body.upper = joint.limits->upper;
      if (!std::isfinite(body.lower) || !std::isfinite(body.upper))
        throw InputError("joint '" + joint.name + "' limit", "limits must be finite (a continuous joint has none)");
      if (!(body.lower < body.upper))
        throw InputError("joint '" + joint.name + "' limit", "lower limit must be below the upper limit");
    }
    return body;
  }

  // Puts bodies in the order of options_.dynamic_joints, which must list every parent before its children.
  void reorder_bodies() {
    std::vector<int> new_index(model_.bodies.size());
    for (std::size_t i = 0; i < options_.dynamic_joints.size(); ++i)
      new_index[model_.body_index_of_joint(options_.dynamic_joints[i])] = static_cast<int>(i);
    std::vector<Body> ordered(model_.bodies.size());
    for (std::size_t old = 0; old < model_.bodies.size(); ++old) {
      Body body = model_.bodies[old];
      if (body.parent >= 0) body.parent = new_index[body.parent];
      if (body.parent >= new_index[old])
        throw InputError("joints[" + std::to_string(new_index[old]) + "]",
                         "joint '" + body.joint_name + "' is listed before its parent joint '" +
                             model_.bodies[model_.bodies[old].parent].joint_name + "'");
      ordered[new_index[old]] = std::move(body);
    }
    model_.bodies = std::move(ordered);
    for (Frame& frame : model_.frames)
      if (frame.body >= 0) frame.body = new_index[frame.body];
    for (Visual& visual : model_.visuals)
      if (visual.body >= 0) visual.body = new_index[visual.body];
  }

  const urdf::ModelInterface& urdf_;
  std::filesystem::path base_dir_;
  const UrdfOptions& options_;
  std::vector<InputWarning>& warnings_;
  std::set<std::string> warned_meshes_;  // mesh URIs already reported missing
  std::set<std::string> dynamic_;
  std::set<std::string> visited_;  // links
  Model model_;
};

// source names the file in the xacro refusal; empty for a string.
Model load_urdf_text(const std::string& urdf_xml, const std::string& source, const std::filesystem::path& base_dir,
                     const UrdfOptions& options, std::vector<InputWarning>& warnings) {
  refuse_xacro(urdf_xml, source);
  check_urdf_numbers(urdf_xml);
  const urdf::ModelInterfaceSharedPtr urdf = parse_urdf(urdf_xml);
  return ModelBuilder(*urdf, base_dir, options, warnings).build();
}

}  // namespace

Model load_urdf_string(const std::string& urdf_xml, const std::filesystem::path& base_dir, const UrdfOptions& options,
                        std::vector<InputWarning>& warnings) {
  return load_urdf_text(urdf_xml, "", base_dir, options, warnings);
}

Model load_urdf_string(const std::string& urdf_xml, const std::filesystem::path& base_dir, const UrdfOptions& options) {
  std::vector<InputWarning> ignored;
  return load_urdf_string(urdf_xml, base_dir, options, ignored);
}

Model load_urdf_file(const std::filesystem::path& urdf_path, const UrdfOptions& options,
                     std::vector<InputWarning>& warnings) {
  const std::string text = read_text_file(urdf_path, "urdf", kMaxUrdfFileBytes);
  return load_urdf_text(text, urdf_path.string(), urdf_path.parent_path(), options, warnings);
}

Model load_urdf_file(const std::filesystem::path& urdf_path, const UrdfOptions& options) {
  std::vector<InputWarning> ignored;
  return load_urdf_file(urdf_path, options, ignored);
}

}  // namespace nnm
