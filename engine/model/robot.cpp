#include "engine/model/robot.hpp"

#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <numbers>

#include "engine/common/errors.hpp"
#include "engine/model/elastic_json.hpp"
#include "engine/model/json_fields.hpp"
#include "engine/model/urdf_loader.hpp"

namespace nnm {
namespace {
namespace jf = json_fields;
constexpr double kRadPerDeg = std::numbers::pi / 180.0;

nlohmann::json read_json_file(const std::filesystem::path& path) {
  std::ifstream file(path);
  if (!file) throw InputError("model", "cannot read model file '" + path.string() + "'");
  const std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  return jf::parse_document(text, "model", "'" + path.string() + "'");
}

Eigen::VectorXd non_negative(Eigen::VectorXd values, const std::string& path) {
  for (Eigen::Index i = 0; i < values.size(); ++i)
    if (values[i] < 0.0) throw InputError(path, "must not be negative");
  return values;
}

Eigen::VectorXd positive(Eigen::VectorXd values, const std::string& path) {
  for (Eigen::Index i = 0; i < values.size(); ++i)
    if (!(values[i] > 0.0)) throw InputError(path, "must be positive");
  return values;
}

std::vector<std::string> joint_names(const nlohmann::json& file) {
  const nlohmann::json& joints = jf::member(file, "", "joints");
  if (!joints.is_array() || joints.empty()) throw InputError("joints", "must be a non-empty array of joint names");
  std::vector<std::string> names;
  for (std::size_t i = 0; i < joints.size(); ++i) names.push_back(jf::text(joints[i], "joints[" + std::to_string(i) + "]"));
  return names;
}

UrdfOptions urdf_options(const nlohmann::json& file, const std::filesystem::path& model_dir) {
  UrdfOptions options;
  options.dynamic_joints = joint_names(file);
  if (file.contains("locked")) {
    const nlohmann::json& locked = file["locked"];
    if (!locked.is_object()) throw InputError("locked", "must be an object mapping joint names to values");
    for (const auto& item : locked.items()) options.locked[item.key()] = jf::number(item.value(), "locked." + item.key());
  }
  if (file.contains("package_paths")) {
    const nlohmann::json& paths = file["package_paths"];
    if (!paths.is_array()) throw InputError("package_paths", "must be an array of directories");
    for (std::size_t i = 0; i < paths.size(); ++i) {
      std::filesystem::path dir = jf::text(paths[i], "package_paths[" + std::to_string(i) + "]");
      options.package_paths.push_back(dir.is_relative() ? model_dir / dir : dir);
    }
  }
  if (file.contains("gravity")) options.gravity_W = jf::number_array(file["gravity"], "gravity", 3);
  return options;
}

std::vector<ElasticSpec> elastic_specs(const nlohmann::json& file, const std::vector<std::string>& joints) {
  const nlohmann::json& elastic = jf::member(file, "", "elastic");
  if (!elastic.is_object()) throw InputError("elastic", "must be an object with 'default' and per-joint entries");
  for (const auto& item : elastic.items()) {
    const bool known = item.key() == "default" || std::find(joints.begin(), joints.end(), item.key()) != joints.end();
    if (!known) throw InputError("elastic." + item.key(), "not 'default' and not one of the model's joints");
  }
  std::vector<ElasticSpec> specs;
  for (const std::string& joint : joints) {
    if (elastic.contains(joint))
      specs.push_back(parse_elastic_spec(elastic[joint], "elastic." + joint));
    else if (elastic.contains("default"))
      specs.push_back(parse_elastic_spec(elastic["default"], "elastic.default"));
    else
      throw InputError("elastic." + joint, "no element for this joint and no 'default'");
  }
  return specs;
}

void add_tcp(const nlohmann::json& file, Robot& robot) {
  const nlohmann::json& tcp = jf::member(file, "", "tcp");
  jf::require_keys_within(tcp, "tcp", {"name", "link", "xyz"});
  const std::string name = jf::text(jf::member(tcp, "tcp", "name"), "tcp.name");
  robot.tcp_link = jf::text(jf::member(tcp, "tcp", "link"), "tcp.link");
  const int link = robot.rigid.frame_index(robot.tcp_link);
  if (link < 0) throw InputError("tcp.link", "no link named '" + robot.tcp_link + "' in the URDF");
  Eigen::Isometry3d X_LT = Eigen::Isometry3d::Identity();
  X_LT.translation() = jf::number_array(jf::member(tcp, "tcp", "xyz"), "tcp.xyz", 3);
  const Frame& link_frame = robot.rigid.frames[link];
  const int existing = robot.rigid.frame_index(name);
  if (existing >= 0 && existing != link) {
    // A URDF link of that name already exists (e.g. a massless palm link): it must agree with tcp.xyz.
    const Frame& frame = robot.rigid.frames[existing];
    const Eigen::Isometry3d X_BT = link_frame.X_BF * X_LT;
    if (frame.body != link_frame.body || (frame.X_BF.translation() - X_BT.translation()).norm() > 1e-9)
      throw InputError("tcp.name", "a URDF link '" + name + "' exists elsewhere than tcp.link + tcp.xyz");
    robot.tcp_frame = existing;
    return;
  }
  if (existing == link) throw InputError("tcp.name", "must differ from tcp.link");
  robot.rigid.frames.push_back(Frame{name, link_frame.body, link_frame.X_BF * X_LT});
  robot.tcp_frame = static_cast<int>(robot.rigid.frames.size()) - 1;
}

std::vector<Preset> presets(const nlohmann::json& file, int n) {
  std::vector<Preset> out;
  if (!file.contains("presets")) return out;
  const nlohmann::json& list = file["presets"];
  if (!list.is_array()) throw InputError("presets", "must be an array");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = "presets[" + std::to_string(i) + "]";
    jf::require_keys_within(list[i], path, {"name", "sigma_deg", "q_eq_deg"});
    Preset preset;
    preset.name = jf::text(jf::member(list[i], path, "name"), path + ".name");
    for (const Preset& other : out)
      if (other.name == preset.name) throw InputError(path + ".name", "preset '" + preset.name + "' is defined twice");
    preset.sigma_rad = kRadPerDeg * jf::scalar_or_array(jf::member(list[i], path, "sigma_deg"), path + ".sigma_deg", n);
    preset.q_eq_rad = kRadPerDeg * jf::number_array(jf::member(list[i], path, "q_eq_deg"), path + ".q_eq_deg", n);
    out.push_back(std::move(preset));
  }
  return out;
}

}  // namespace

const Preset& Robot::preset(const std::string& preset_name) const {
  std::string known;
  for (const Preset& p : presets) {
    if (p.name == preset_name) return p;
    known += (known.empty() ? "" : ", ") + ("'" + p.name + "'");
  }
  throw InputError("preset", "no preset '" + preset_name + "' (known: " + (known.empty() ? "none" : known) + ")");
}

Robot load_robot(const std::filesystem::path& model_path) {
  const nlohmann::json file = read_json_file(model_path);
  jf::require_keys_within(file, "", {"name", "urdf", "package_paths", "joints", "locked", "gravity", "elastic",
                                     "sigma_deg", "motor_inertia", "motor_torque_limit", "friction", "motor_pd", "tcp",
                                     "presets"});
  Robot robot;
  robot.model_path = std::filesystem::absolute(model_path);
  const std::filesystem::path model_dir = robot.model_path.parent_path();
  robot.name = jf::text(jf::member(file, "", "name"), "name");
  const std::filesystem::path urdf = jf::text(jf::member(file, "", "urdf"), "urdf");
  robot.urdf_path = urdf.is_relative() ? model_dir / urdf : urdf;
  const UrdfOptions options = urdf_options(file, model_dir);
  robot.rigid = load_urdf_file(robot.urdf_path, options);
  robot.rigid.name = robot.name;
  const int n = robot.dof();
  robot.elastic = elastic_specs(file, options.dynamic_joints);
  robot.sigma_default_rad = kRadPerDeg * jf::scalar_or_array(jf::member(file, "", "sigma_deg"), "sigma_deg", n);
  robot.motor_inertia_kgm2 = positive(jf::scalar_or_array(jf::member(file, "", "motor_inertia"), "motor_inertia", n), "motor_inertia");
  robot.motor_torque_limit_Nm =
      file.contains("motor_torque_limit")
          ? positive(jf::scalar_or_array(file["motor_torque_limit"], "motor_torque_limit", n), "motor_torque_limit")
          : Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  const nlohmann::json& friction = jf::member(file, "", "friction");
  jf::require_keys_within(friction, "friction", {"motor", "link"});
  robot.motor_friction_Nms_rad = non_negative(jf::scalar_or_array(jf::member(friction, "friction", "motor"), "friction.motor", n), "friction.motor");
  robot.link_friction_Nms_rad = non_negative(jf::scalar_or_array(jf::member(friction, "friction", "link"), "friction.link", n), "friction.link");
  const nlohmann::json& pd = jf::member(file, "", "motor_pd");
  jf::require_keys_within(pd, "motor_pd", {"kp", "kd"});
  robot.motor_kp_Nm_rad = positive(jf::scalar_or_array(jf::member(pd, "motor_pd", "kp"), "motor_pd.kp", n), "motor_pd.kp");
  robot.motor_kd_Nms_rad = positive(jf::scalar_or_array(jf::member(pd, "motor_pd", "kd"), "motor_pd.kd", n), "motor_pd.kd");
  add_tcp(file, robot);
  robot.presets = presets(file, n);
  elastic_elements_at(robot, robot.sigma_default_rad);  // the default sigma must be in range
  for (const Preset& preset : robot.presets) elastic_elements_at(robot, preset.sigma_rad);
  return robot;
}

std::vector<ElasticElement> elastic_elements_at(const Robot& robot, const Eigen::VectorXd& sigma_rad) {
  if (sigma_rad.size() != robot.dof())
    throw InputError("sigma_deg", "needs one value or " + std::to_string(robot.dof()) + " values");
  std::vector<ElasticElement> elements;
  for (int i = 0; i < robot.dof(); ++i) {
    const SigmaRange range = sigma_range(robot.elastic[i]);
    const bool adjustable = range.upper_rad > range.lower_rad;
    if (!std::isfinite(sigma_rad[i]) || (adjustable && (sigma_rad[i] < range.lower_rad - 1e-12 || sigma_rad[i] > range.upper_rad + 1e-12)))
      throw InputError("sigma_deg", "sigma " + std::to_string(sigma_rad[i] / kRadPerDeg) + " deg for joint '" +
                                        robot.rigid.bodies[i].joint_name + "' is outside " +
                                        std::to_string(range.lower_rad / kRadPerDeg) + " .. " +
                                        std::to_string(range.upper_rad / kRadPerDeg) + " deg");
    elements.push_back(make_elastic_element(robot.elastic[i], sigma_rad[i]));
  }
  return elements;
}

}  // namespace nnm
