#include "server/api/preset_checks.hpp"

#include "engine/model/equilibrium_margins.hpp"
#include "engine/modes/equilibrium.hpp"

namespace nnm::api {

PresetCheck check_presets(const Robot& robot) {
  PresetCheck check;
  for (std::size_t i = 0; i < robot.presets.size(); ++i) {
    const Preset& preset = robot.presets[i];
    const std::string path = "presets[" + std::to_string(i) + "]";
    try {
      const Equilibrium eq = checked_equilibrium(robot, preset_setup(preset));
      std::vector<DeflectionBound> bounds;
      for (const ElasticElement& element : elastic_elements_at(robot, preset.sigma_rad))
        bounds.push_back(elastic_deflection_bound(element));
      const std::vector<InputWarning> near =
          equilibrium_margin_warnings(robot, bounds, eq.q_rad, eq.theta_rad, path + ".q_eq_deg");
      check.warnings.insert(check.warnings.end(), near.begin(), near.end());
    } catch (const InputError& e) {
      check.errors.emplace_back(path + "." + e.field(), "preset '" + preset.name + "': " + e.reason());
    }
  }
  return check;
}

}  // namespace nnm::api
