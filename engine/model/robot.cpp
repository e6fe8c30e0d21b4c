#include "engine/model/robot.hpp"

#include <cmath>

#include "engine/common/angles.hpp"
#include "engine/common/given_text.hpp"
#include "engine/common/number_text.hpp"

namespace nnm {
const Preset& Robot::preset(const std::string& preset_name) const {
  std::string known;
  for (const Preset& p : presets) {
    if (p.name == preset_name) return p;
    known += (known.empty() ? "" : ", ") + ("'" + p.name + "'");
  }
  throw InputError("preset", "no preset " + quoted_given(preset_name) + " (known: " + (known.empty() ? "none" : known) + ")");
}

Robot load_robot(const std::filesystem::path& model_path) {
  ModelCheck check = check_model_file(model_path);
  if (!check.errors.empty()) throw check.errors.front();
  return std::move(*check.robot);
}

void check_sigma(const Robot& robot, const Eigen::VectorXd& sigma_rad) {
  if (sigma_rad.size() != robot.dof())
    throw InputError("sigma_deg", "must have " + std::to_string(robot.dof()) + " entries");
  for (int i = 0; i < robot.dof(); ++i) {
    const SigmaRange range = sigma_range(robot.elastic[i]);
    const bool adjustable = range.upper_rad > range.lower_rad;
    if (!std::isfinite(sigma_rad[i]) || (adjustable && (sigma_rad[i] < range.lower_rad - 1e-12 || sigma_rad[i] > range.upper_rad + 1e-12)))
      throw InputError("sigma_deg", "sigma " + number_text(sigma_rad[i] / kRadPerDeg) + " deg for joint '" +
                                        robot.rigid.bodies[i].joint_name + "' is outside " +
                                        number_text(range.lower_rad / kRadPerDeg) + " .. " +
                                        number_text(range.upper_rad / kRadPerDeg) + " deg");
  }
}

std::vector<ElasticElement> elastic_elements_at(const Robot& robot, const Eigen::VectorXd& sigma_rad) {
  check_sigma(robot, sigma_rad);
  std::vector<ElasticElement> elements;
  for (int i = 0; i < robot.dof(); ++i) elements.push_back(make_elastic_element(robot.elastic[i], sigma_rad[i]));
  return elements;
}

}  // namespace nnm
