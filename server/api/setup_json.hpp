#pragma once
// The stiffness preset and equilibrium of a request (SetupRequest) from its body, and as JSON: the one reader and writer
// of sigma, q_eq and theta for modes, simulations, comparisons and design samples.
#include <nlohmann/json.hpp>

#include "engine/model/robot.hpp"
#include "engine/model/setup_request.hpp"

namespace nnm::api {

// The body's preset (which brings its sigma and q_eq), or sigma_deg (a number for every joint or one per joint;
// default the model's) with exactly one of q_eq_deg and theta_deg; a key whose value is null counts as left out (so
// setup_json's degrees read back). InputError "preset", "sigma_deg", "q_eq_deg" or "theta_deg" as validate_setup names
// them.
SetupRequest setup_request_from_json(const nlohmann::json& body, const Robot& robot);

enum class AngleUnit { rad, deg };

// {"sigma_<unit>", "q_eq_<unit>", "theta_<unit>"}, each an array or null when not given (a design sample found both
// q_eq and theta): in radians the canonical requests' keys, in degrees a body setup_request_from_json reads back.
nlohmann::json setup_json(const SetupRequest& setup, AngleUnit unit);

}  // namespace nnm::api
