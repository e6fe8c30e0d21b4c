#pragma once
// The modes request of `nnm modes` and POST /api/modes (docs/api.md) <-> ModesRequest, the result as JSON (issue 3) and
// CSV, and the canonical request for hashing. Degrees only where a key ends in _deg; the result is SI and radians.
#include <nlohmann/json.hpp>
#include <string>

#include "engine/model/robot.hpp"
#include "engine/modes/modes.hpp"

namespace nnm::api {

// Largest orbit energy and point budget a request may ask for.
inline constexpr double kMaxModesEnergyJ = 1000.0;
inline constexpr int kMaxModesPoints = 500;
// The continuation's step cap a request may set (ContinuationOptions::max_step_rad): below, a budget of points covers
// nothing; above the default the branch-jump guards are untested.
inline constexpr double kMinModesStepRad = 1e-4, kMaxModesStepRad = 0.3;

// The request for robot ("model" may be present: the caller resolved it): preset | sigma_deg + q_eq_deg |
// sigma_deg + theta_deg, generators ("all" or 1-based mode numbers, listed once each), max_energy [J], max_points,
// at_branch_point ("continue", the default: flag and go on; "stop": end there; "switch": follow the branch bifurcating
// at the first one).
// Strict: an unknown key, a wrong type, a non-finite number or a value out of range throws InputError naming the JSON
// path. Generators come out sorted.
ModesRequest modes_request_from_json(const nlohmann::json& body, const Robot& robot);

// Every field resolved (preset to its values, "all" to the mode list, defaults filled), SI, keys sorted: requests that
// compute the same thing dump to the same string.
nlohmann::json canonical_modes_json(const ModesRequest& request, const std::string& model_id);

// One generator point as in the result's "points" (and the WebSocket's generator_point messages): energy, q_plus,
// q_minus, period, frequency_hz, floquet [[re, im], ..], stable, branch_point, switched_branch, max_deflection,
// within_limits, within_deflection_bounds.
nlohmann::json generator_point_to_json(const GeneratorPoint& point);

// The result of `nnm modes --out` and GET /api/results/{id}: joints, equilibrium {q, theta, V}, linear_modes [{index,
// omega, frequency_hz, shape, dominant_joint}], generators [{index, stop_reason, stop_detail, points, orbits [{t, q, qd,
// palm}] (one per point, half a period each), fourier {references [{period, mean, cos, sin, fit_error}]}}], timing
// {seconds, points}, cancelled.
nlohmann::json modes_result_to_json(const ModesResult& result, const Robot& robot);

// One row per generator point of a modes result JSON: generator, point, energy, period, frequency_hz, stable,
// branch_point, switched_branch, within_limits, within_deflection_bounds, q_plus_*, q_minus_*, max_deflection_*.
std::string modes_csv(const nlohmann::json& result);

// The eigenmanifold samples of one generator (index 1-based) of a modes result JSON, one row per sample: point, t,
// q_*, qd_*, palm_x, palm_y, palm_z.
std::string modes_orbits_csv(const nlohmann::json& result, int generator);

}  // namespace nnm::api
