#pragma once
// An elastic-joint robot as its model file (JSON next to the URDF) describes it.
#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "engine/common/errors.hpp"
#include "engine/common/warnings.hpp"
#include "engine/elastic/elastic.hpp"
#include "engine/model/model.hpp"

namespace nnm {

// A named stiffness preset and link equilibrium from the study.
struct Preset {
  std::string name;
  Eigen::VectorXd sigma_rad;
  Eigen::VectorXd q_eq_rad;
};

// Everything a model file says: rigid model (with the TCP frame), elastic elements, drives, friction, presets.
struct Robot {
  std::string name;
  std::filesystem::path model_path;
  std::filesystem::path urdf_path;
  Model rigid;
  int tcp_frame = -1;                          // index into rigid.frames
  std::string tcp_link;
  std::vector<ElasticSpec> elastic;            // one per joint, in q order
  Eigen::VectorXd sigma_default_rad;
  Eigen::VectorXd motor_inertia_kgm2;          // B, diagonal
  Eigen::VectorXd motor_torque_limit_Nm;       // |u_i| bound of the simulation; infinite unless the file gives one
  Eigen::VectorXd motor_friction_Nms_rad;      // D_m, diagonal
  Eigen::VectorXd link_friction_Nms_rad;       // D_l, diagonal
  Eigen::VectorXd motor_kp_Nm_rad;
  Eigen::VectorXd motor_kd_Nms_rad;
  std::vector<Preset> presets;
  std::vector<InputWarning> warnings;             // what the file left to a default or got close to a bound
  std::vector<InputWarning> simulation_defaults;  // defaults only a simulation uses (motors, friction, PD gains)
  int dof() const { return rigid.dof(); }
  // The preset of that name; throws InputError("preset") listing the known ones.
  const Preset& preset(const std::string& preset_name) const;
};

// Everything wrong with a model file at once: each error names its field; robot is set only when there is none.
struct ModelCheck {
  std::optional<Robot> robot;
  std::vector<InputError> errors;
  std::vector<InputWarning> warnings;  // the robot's warnings and simulation defaults (also when it has errors)
};

// Reads a model file and its URDF, collecting every problem (an unknown key, a wrong value, a preset outside the
// joint limits, ...) rather than stopping at the first. Defaults (README "Model files"): sigma_deg where no element
// depends on it, gravity, motor_inertia, friction, motor_pd, tcp.
ModelCheck check_model_file(const std::filesystem::path& model_path);

// check_model_file's robot; throws its first InputError.
Robot load_robot(const std::filesystem::path& model_path);

// One sigma per joint, each finite and inside its element's range; InputError("sigma_deg") otherwise.
void check_sigma(const Robot& robot, const Eigen::VectorXd& sigma_rad);

// The elastic elements at a stiffness preset (one sigma per joint); throws InputError("sigma_deg") out of range.
std::vector<ElasticElement> elastic_elements_at(const Robot& robot, const Eigen::VectorXd& sigma_rad);

}  // namespace nnm
