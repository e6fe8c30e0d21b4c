#pragma once
// Each preset of a model checked as a modes request with that preset would be, naming the preset (not a request
// field), with its equilibrium's closeness to a joint limit or deflection bound as warnings.
#include <vector>

#include "engine/common/errors.hpp"
#include "engine/common/warnings.hpp"
#include "engine/model/robot.hpp"

namespace nnm::api {

struct PresetCheck {
  std::vector<InputError> errors;      // fields "presets[N].q_eq_deg" (or .sigma_deg)
  std::vector<InputWarning> warnings;  // fields "presets[N].q_eq_deg"
};

PresetCheck check_presets(const Robot& robot);

}  // namespace nnm::api
