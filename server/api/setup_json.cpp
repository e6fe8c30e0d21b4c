#include "server/api/setup_json.hpp"

#include <string>

#include "engine/common/angles.hpp"
#include "engine/common/errors.hpp"
#include "engine/model/json_fields.hpp"

namespace nnm::api {
namespace {

namespace jf = json_fields;
using json = nlohmann::json;

const char* unit_suffix(AngleUnit unit) {
  switch (unit) {
    case AngleUnit::rad: return "_rad";
    case AngleUnit::deg: return "_deg";
  }
  return "";
}

double per_radian(AngleUnit unit) {
  switch (unit) {
    case AngleUnit::rad: return 1.0;
    case AngleUnit::deg: return kDegPerRad;
  }
  return 0.0;
}

json angles_json(const std::optional<Eigen::VectorXd>& angles_rad, AngleUnit unit) {
  if (!angles_rad) return nullptr;
  json out = json::array();
  for (double x : *angles_rad) out.push_back(x * per_radian(unit));
  return out;
}

// A key with a value: null is the writer's "not given", the same as leaving the key out.
bool given(const json& body, const char* key) { return body.contains(key) && !body[key].is_null(); }

}  // namespace

SetupRequest setup_request_from_json(const json& body, const Robot& robot) {
  const int n = robot.dof();
  const bool preset = given(body, "preset"), q_eq = given(body, "q_eq_deg"), theta = given(body, "theta_deg");
  if (preset + q_eq + theta != 1)
    throw InputError(preset ? "preset" : "q_eq_deg", "give exactly one of preset, q_eq_deg and theta_deg");
  SetupRequest setup;
  if (preset) {
    if (given(body, "sigma_deg")) throw InputError("sigma_deg", "a preset brings its own sigma: leave sigma_deg out");
    setup = preset_setup(robot.preset(jf::text(body["preset"], "preset")));
  } else {
    setup.sigma_rad = given(body, "sigma_deg")
                          ? Eigen::VectorXd(kRadPerDeg * jf::scalar_or_array(body["sigma_deg"], "sigma_deg", n))
                          : robot.sigma_default_rad;
    if (q_eq) setup.q_eq_rad = kRadPerDeg * jf::number_array(body["q_eq_deg"], "q_eq_deg", n);
    else setup.theta_rad = kRadPerDeg * jf::number_array(body["theta_deg"], "theta_deg", n);
  }
  validate_setup(robot, setup);
  return setup;
}

json setup_json(const SetupRequest& setup, AngleUnit unit) {
  const std::string suffix = unit_suffix(unit);
  return {{"sigma" + suffix, angles_json(setup.sigma_rad, unit)},
          {"q_eq" + suffix, angles_json(setup.q_eq_rad, unit)},
          {"theta" + suffix, angles_json(setup.theta_rad, unit)}};
}

}  // namespace nnm::api
