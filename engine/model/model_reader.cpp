// check_model_file: the model file read section by section, each problem collected with its field, none fatal to the
// sections that do not depend on it.
#include <algorithm>
#include <cstdlib>
#include <limits>
#include <sstream>

#include "engine/common/angles.hpp"
#include "engine/common/number_text.hpp"
#include "engine/model/elastic_json.hpp"
#include "engine/model/json_fields.hpp"
#include "engine/model/model_defaults.hpp"
#include "engine/model/per_joint.hpp"
#include "engine/model/robot.hpp"
#include "engine/model/text_file.hpp"
#include "engine/model/urdf_loader.hpp"

namespace nnm {
namespace {
namespace jf = json_fields;
using nlohmann::json;
constexpr const char* kTopLevelKeys[] = {"name",     "urdf",     "package_paths", "joints",        "locked",
                                         "gravity",  "elastic",  "sigma_deg",     "motor_inertia", "motor_torque_limit",
                                         "friction", "motor_pd", "tcp",           "presets"};

json read_json_file(const std::filesystem::path& path) {
  return jf::parse_document(read_text_file(path, "model", kMaxModelFileBytes), "model", "'" + path.string() + "'");
}

// ROS_PACKAGE_PATH's directories (colon-separated), in order.
std::vector<std::filesystem::path> ros_package_path() {
  std::vector<std::filesystem::path> dirs;
  const char* value = std::getenv("ROS_PACKAGE_PATH");
  std::stringstream list(value ? value : "");
  for (std::string dir; std::getline(list, dir, ':');)
    if (!dir.empty()) dirs.emplace_back(dir);
  return dirs;
}

class ModelReader {
 public:
  ModelReader(const json& file, const std::filesystem::path& model_path) : file_(file) {
    robot_.model_path = std::filesystem::absolute(model_path);
    model_dir_ = robot_.model_path.parent_path();
  }

  ModelCheck read() {
    check_top_level_keys();
    attempt([&] { robot_.name = jf::text(jf::member(file_, "", "name"), "name"); });
    const bool urdf_named = attempt([&] {
      const std::filesystem::path urdf = jf::text(jf::member(file_, "", "urdf"), "urdf");
      robot_.urdf_path = urdf.is_relative() ? model_dir_ / urdf : urdf;
    });
    const bool joints_ok = attempt([&] { read_joints(); });
    const bool options_ok = read_urdf_options();
    const bool rigid_ok = urdf_named && joints_ok && options_ok && attempt([&] { load_rigid(); });
    if (joints_ok) read_per_joint_sections(rigid_ok);
    if (rigid_ok) attempt([&] { read_tcp(); });
    return finish();
  }

 private:
  // Runs one section; an InputError is recorded (once) and the section counts as failed.
  template <class Section>
  bool attempt(Section&& section) {
    try {
      section();
      return true;
    } catch (const InputError& e) {
      const bool seen = std::any_of(errors_.begin(), errors_.end(), [&](const InputError& other) {
        return other.field() == e.field() && other.reason() == e.reason();
      });
      if (!seen) errors_.push_back(e);  // a shared "default" element fails once, not once per joint
      return false;
    }
  }

  void check_top_level_keys() {
    if (!file_.is_object()) throw InputError("model", "must be a JSON object");
    std::string known;
    for (const char* key : kTopLevelKeys) known += (known.empty() ? "" : ", ") + std::string(key);
    for (const auto& item : file_.items())
      if (std::none_of(std::begin(kTopLevelKeys), std::end(kTopLevelKeys), [&](const char* k) { return item.key() == k; }))
        attempt([&] { throw InputError(item.key(), "unknown key (known: " + known + ")"); });
  }

  void read_joints() {
    const json& joints = jf::member(file_, "", "joints");
    if (!joints.is_array() || joints.empty()) throw InputError("joints", "must be a non-empty array of joint names");
    for (std::size_t i = 0; i < joints.size(); ++i) joints_.push_back(jf::text(joints[i], jf::indexed("joints", i)));
  }

  bool read_urdf_options() {
    options_.dynamic_joints = joints_;
    bool ok = true;
    if (file_.contains("locked")) {
      const json& locked = file_["locked"];
      ok &= attempt([&] { if (!locked.is_object()) throw InputError("locked", "must be an object mapping joint names to values"); });
      if (locked.is_object())
        for (const auto& item : locked.items())
          ok &= attempt([&] { options_.locked[item.key()] = jf::number(item.value(), "locked." + item.key()); });
    }
    ok &= attempt([&] { read_package_paths(); });
    if (file_.contains("gravity"))
      ok &= attempt([&] { options_.gravity_W = jf::number_array(file_["gravity"], "gravity", 3); });
    else
      robot_.warnings.push_back({"gravity", "not given: (0, 0, -9.81) m/s^2 in the URDF's root frame is assumed"});
    return ok;
  }

  // The model file's package_paths, then ROS_PACKAGE_PATH, then the model file's directory and its parents (the URDF
  // loader then adds the URDF's directory and its parents).
  void read_package_paths() {
    if (file_.contains("package_paths")) {
      const json& paths = file_["package_paths"];
      if (!paths.is_array()) throw InputError("package_paths", "must be an array of directories");
      for (std::size_t i = 0; i < paths.size(); ++i) {
        const std::filesystem::path dir = jf::text(paths[i], jf::indexed("package_paths", i));
        options_.package_paths.push_back(dir.is_relative() ? model_dir_ / dir : dir);
      }
    }
    for (const std::filesystem::path& dir : ros_package_path()) options_.package_paths.push_back(dir);
    for (std::filesystem::path dir = model_dir_; !dir.empty(); dir = dir.parent_path()) {
      options_.package_paths.push_back(dir);
      if (dir == dir.parent_path()) break;
    }
  }

  void load_rigid() {
    robot_.rigid = load_urdf_file(robot_.urdf_path, options_, robot_.warnings);
    robot_.rigid.name = robot_.name;
  }

  void read_per_joint_sections(bool rigid_ok) {
    elastic_ok_ = read_elastic();
    const bool sigma_ok = elastic_ok_ && attempt([&] { read_default_sigma(); });
    const bool motors_ok = attempt([&] { read_motor_inertia(); });
    attempt([&] { read_motor_torque_limit(); });
    attempt([&] { read_friction(); });
    if (elastic_ok_ && motors_ok) read_motor_pd();
    read_presets(rigid_ok);
    if (sigma_ok && rigid_ok) attempt([&] { elastic_elements_at(robot_, robot_.sigma_default_rad); });
  }

  bool read_elastic() {
    const json* elastic = nullptr;
    if (!attempt([&] {
          elastic = &jf::member(file_, "", "elastic");
          if (!elastic->is_object()) throw InputError("elastic", "must be an object with 'default' and per-joint entries");
        }))
      return false;
    bool ok = true;
    for (const auto& item : elastic->items())
      if (item.key() != "default" && std::find(joints_.begin(), joints_.end(), item.key()) == joints_.end())
        ok &= attempt([&] { throw InputError("elastic." + item.key(), "not 'default' and not one of the model's joints"); });
    for (std::size_t i = 0; i < joints_.size(); ++i) {
      const std::string& joint = joints_[i];
      ok &= attempt([&] {
        if (elastic->contains(joint))
          robot_.elastic.push_back(parse_elastic_spec((*elastic)[joint], "elastic." + joint));
        else if (elastic->contains("default"))
          robot_.elastic.push_back(parse_elastic_spec_for_joint((*elastic)["default"], "elastic.default", joints_, static_cast<int>(i)));
        else
          throw InputError("elastic." + joint, "no element for this joint and no 'default'");
      });
    }
    return ok;
  }

  // sigma_deg of the file or of a preset (at `path` in `object`), optional where no element depends on sigma; empty
  // when it is not given and the elements failed to read (whether it was needed is then unknown).
  Eigen::VectorXd sigma_at(const json& object, const std::string& path) const {
    if (object.contains("sigma_deg")) return kRadPerDeg * per_joint_numbers(object["sigma_deg"], path + "sigma_deg", joints_);
    if (!elastic_ok_) return Eigen::VectorXd();
    for (std::size_t i = 0; i < joints_.size(); ++i)
      if (sigma_range(robot_.elastic[i]).has_effect())
        throw InputError(path + "sigma_deg", std::string("missing: joint '") + joints_[i] + "' has a " +
                                                 elastic_type_name(robot_.elastic[i]) + " element whose stiffness depends on it");
    return default_sigma_rad(robot_.elastic);
  }

  void read_default_sigma() { robot_.sigma_default_rad = sigma_at(file_, ""); }

  void read_motor_inertia() {
    if (file_.contains("motor_inertia")) {
      robot_.motor_inertia_kgm2 = per_joint_numbers(file_["motor_inertia"], "motor_inertia", joints_, Bound::positive);
      return;
    }
    robot_.motor_inertia_kgm2 = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(joints_.size()), kDefaultMotorInertia_kgm2);
    robot_.simulation_defaults.push_back({"motor_inertia", "not given: simulations use " +
                                                               number_text(kDefaultMotorInertia_kgm2) + " kg m^2 per joint"});
  }

  // Optional: without it the motors' inputs are unbounded (a scenario's torque_limit_Nm still applies).
  void read_motor_torque_limit() {
    robot_.motor_torque_limit_Nm = file_.contains("motor_torque_limit")
                                       ? per_joint_numbers(file_["motor_torque_limit"], "motor_torque_limit", joints_, Bound::positive)
                                       : Eigen::VectorXd::Constant(static_cast<Eigen::Index>(joints_.size()),
                                                                   std::numeric_limits<double>::infinity());
  }

  void read_friction() {
    const Eigen::Index n = static_cast<Eigen::Index>(joints_.size());
    robot_.motor_friction_Nms_rad = robot_.link_friction_Nms_rad = Eigen::VectorXd::Zero(n);
    if (!file_.contains("friction")) {
      robot_.simulation_defaults.push_back({"friction", "not given: simulations use no friction (motor and link 0 N m s/rad)"});
      return;
    }
    const json& friction = file_["friction"];
    jf::require_keys_within(friction, "friction", {"motor", "link"});
    for (const auto& [key, target] : {std::pair{"motor", &robot_.motor_friction_Nms_rad}, {"link", &robot_.link_friction_Nms_rad}}) {
      const std::string path = std::string("friction.") + key;
      if (friction.contains(key))
        // Init-captures: clang 14 (the fuzz build) cannot capture structured bindings.
        attempt([&, key = key, target = target] { *target = per_joint_numbers(friction[key], path, joints_, Bound::non_negative); });
      else
        robot_.simulation_defaults.push_back({path, "not given: simulations use 0 N m s/rad"});
    }
  }

  void read_gain(const json& pd, const char* key, Eigen::VectorXd& target, const std::string& default_note) {
    const std::string path = std::string("motor_pd.") + key;
    if (pd.contains(key))
      attempt([&] { target = per_joint_numbers(pd[key], path, joints_, Bound::positive); });
    else
      robot_.simulation_defaults.push_back({path, "not given: simulations use " + default_note});
  }

  void read_motor_pd() {
    const MotorPd fallback = default_motor_pd(robot_);
    robot_.motor_kp_Nm_rad = fallback.kp_Nm_rad;
    robot_.motor_kd_Nms_rad = fallback.kd_Nms_rad;
    const json empty = json::object();
    const json& pd = file_.contains("motor_pd") ? file_["motor_pd"] : empty;
    if (!attempt([&] { jf::require_keys_within(pd, "motor_pd", {"kp", "kd"}); })) return;
    read_gain(pd, "kp", robot_.motor_kp_Nm_rad, fallback.kp_note);
    read_gain(pd, "kd", robot_.motor_kd_Nms_rad, fallback.kd_note);
    if (pd.contains("kp")) append_soft_pd_warning(robot_);
  }

  void read_presets(bool rigid_ok) {
    if (!file_.contains("presets")) return;
    const json& list = file_["presets"];
    if (!attempt([&] { if (!list.is_array()) throw InputError("presets", "must be an array"); })) return;
    for (std::size_t i = 0; i < list.size(); ++i) read_preset(list[i], jf::indexed("presets", i), rigid_ok);
  }

  void read_preset(const json& entry, const std::string& path, bool rigid_ok) {
    Preset preset;
    const bool named = attempt([&] {
      jf::require_keys_within(entry, path, {"name", "sigma_deg", "q_eq_deg"});
      preset.name = jf::text(jf::member(entry, path, "name"), path + ".name");
      if (std::find(preset_names_.begin(), preset_names_.end(), preset.name) != preset_names_.end())
        throw InputError(path + ".name", "preset '" + preset.name + "' is defined twice");
      preset_names_.push_back(preset.name);
    });
    if (!named) return;
    const bool sigma_ok = read_preset_sigma(entry, path, preset);
    const bool q_ok = attempt([&] {
      preset.q_eq_rad = kRadPerDeg * jf::number_array(jf::member(entry, path, "q_eq_deg"), path + ".q_eq_deg",
                                                      static_cast<int>(joints_.size()));
    });
    const bool in_range = sigma_ok && elastic_ok_ && (!rigid_ok || attempt([&] { check_preset_sigma(preset, path); }));
    const bool within = q_ok && (!rigid_ok || check_within_joint_limits(preset, path + ".q_eq_deg"));
    if (in_range && within) robot_.presets.push_back(std::move(preset));
  }

  // A preset's own sigma_deg, or the file's (README "Model files"); false when neither could be read.
  bool read_preset_sigma(const json& entry, const std::string& path, Preset& preset) {
    if (entry.contains("sigma_deg")) return attempt([&] { preset.sigma_rad = sigma_at(entry, path + "."); });
    preset.sigma_rad = robot_.sigma_default_rad;
    return preset.sigma_rad.size() == static_cast<Eigen::Index>(joints_.size());
  }

  void check_preset_sigma(const Preset& preset, const std::string& path) const {
    try {
      elastic_elements_at(robot_, preset.sigma_rad);
    } catch (const InputError& e) {
      throw InputError(path + ".sigma_deg", e.reason());
    }
  }

  bool check_within_joint_limits(const Preset& preset, const std::string& path) {
    bool ok = true;
    for (int i = 0; i < robot_.dof(); ++i) {
      const Body& body = robot_.rigid.bodies[i];
      const double q_deg = preset.q_eq_rad[i] / kRadPerDeg;
      if (preset.q_eq_rad[i] < body.lower || preset.q_eq_rad[i] > body.upper)
        ok = attempt([&] {
          throw InputError(jf::indexed(path, i), number_text(q_deg) + " deg is outside joint '" + body.joint_name +
                                                 "''s limits " + number_text(body.lower / kRadPerDeg) + " .. " +
                                                 number_text(body.upper / kRadPerDeg) + " deg");
        }) && ok;
    }
    return ok;
  }

  void read_tcp() {
    const json empty = json::object();
    const json& tcp = file_.contains("tcp") ? file_["tcp"] : empty;
    jf::require_keys_within(tcp, "tcp", {"name", "link", "xyz"});
    const std::string name = tcp.contains("name") ? jf::text(tcp["name"], "tcp.name") : std::string(kDefaultTcpName);
    robot_.tcp_link = tcp.contains("link") ? jf::text(tcp["link"], "tcp.link") : robot_.rigid.bodies.back().link_name;
    Eigen::Isometry3d X_LT = Eigen::Isometry3d::Identity();
    if (tcp.contains("xyz")) X_LT.translation() = jf::number_array(tcp["xyz"], "tcp.xyz", 3);
    if (!file_.contains("tcp"))
      robot_.simulation_defaults.push_back({"tcp", "not given: the TCP ('" + name + "', the palm of the plots and impacts) "
                                                   "is the origin of '" + robot_.tcp_link + "', the last elastic joint's link"});
    add_tcp_frame(name, X_LT);
  }

  // The TCP frame at X_LT in tcp_link; a URDF link of that name already there (e.g. a massless palm) must agree.
  void add_tcp_frame(const std::string& name, const Eigen::Isometry3d& X_LT) {
    Model& rigid = robot_.rigid;
    const int link = rigid.frame_index(robot_.tcp_link);
    if (link < 0) throw InputError("tcp.link", "no link named '" + robot_.tcp_link + "' in the URDF");
    const Frame& link_frame = rigid.frames[link];
    const int existing = rigid.frame_index(name);
    if (existing == link) throw InputError("tcp.name", "must differ from tcp.link");
    if (existing >= 0) {
      const Frame& frame = rigid.frames[existing];
      const Eigen::Isometry3d X_BT = link_frame.X_BF * X_LT;
      if (frame.body != link_frame.body || (frame.X_BF.translation() - X_BT.translation()).norm() > 1e-9)
        throw InputError("tcp.name", "a URDF link '" + name + "' exists elsewhere than tcp.link + tcp.xyz");
      robot_.tcp_frame = existing;
      return;
    }
    rigid.frames.push_back(Frame{name, link_frame.body, link_frame.X_BF * X_LT});
    robot_.tcp_frame = static_cast<int>(rigid.frames.size()) - 1;
  }

  ModelCheck finish() {
    ModelCheck check;
    check.errors = std::move(errors_);
    check.warnings = robot_.warnings;
    check.warnings.insert(check.warnings.end(), robot_.simulation_defaults.begin(), robot_.simulation_defaults.end());
    if (check.errors.empty()) check.robot = std::move(robot_);
    return check;
  }

  const json& file_;
  std::filesystem::path model_dir_;
  std::vector<std::string> joints_;
  bool elastic_ok_ = false;  // one element per joint in robot_.elastic
  std::vector<std::string> preset_names_;  // of every preset read, valid or not
  UrdfOptions options_;
  Robot robot_;
  std::vector<InputError> errors_;
};

}  // namespace

ModelCheck check_model_file(const std::filesystem::path& model_path) {
  ModelCheck check;
  try {
    const json file = read_json_file(model_path);
    return ModelReader(file, model_path).read();
  } catch (const InputError& e) {  // not a readable JSON object: nothing else can be checked
    check.errors.push_back(e);
  }
  return check;
}

}  // namespace nnm
