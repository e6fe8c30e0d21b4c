#pragma once
// The scenario JSON of `nnm simulate` and POST /api/simulations (issue 4) <-> SimulationRequest, the result as JSON and
// CSV, and the canonical request for hashing. Degrees only where a key ends in _deg; everything else SI.
#include <nlohmann/json.hpp>
#include <string>

#include "engine/model/robot.hpp"
#include "engine/sim/plate_sweep.hpp"
#include "engine/sim/simulate.hpp"

namespace nnm::api {

// A 1-based mode number: an integer within int's range (else "must be an integer", 400) and >= 1 (else 422); whether
// the model has that mode is the engine's request check.
int mode_number(const nlohmann::json& value, const std::string& path);
// "fourier" or "seamed" (ESP tracking's reference, in scenarios and comparisons).
EspReferenceKind esp_reference_kind(const nlohmann::json& value, const std::string& path);

// The scenario for robot ("model" may be present: the caller resolved it). Strict: an unknown key, a wrong type, a
// non-finite number, a negative duration, an unknown controller or preset throw InputError naming the JSON path.
// An energy beyond a generator's reach is found by simulate(), which throws InputError naming the energy field.
SimulationRequest simulation_request_from_json(const nlohmann::json& scenario, const Robot& robot);

// Every field of the request with its defaults resolved, SI, keys sorted: two requests computing the same thing dump
// to the same string (the result cache's key), whether they named a preset or its values.
nlohmann::json canonical_simulation_json(const SimulationRequest& request, const std::string& model_id);

// physics.md 5 metrics: energy_error_ss (RMS of E - E_d after settling) with its band and mean, distance_to_mode,
// palm_var_xy, palm_samples, mechanical_power, energy_balance_error, final_energy, settle_time; NaN as null.
nlohmann::json simulation_metrics_to_json(const SimulationMetrics& metrics);

// The result of `nnm simulate --out` and GET /api/results/{id}: joints, setup, frames (columns), events, palm_marks,
// metrics, stop, timing, solver.
nlohmann::json simulation_result_to_json(const SimulationResult& result, const Robot& robot);

// POST /api/plate_sweeps: the scenario with "heights" (z* [m], 1 .. 200 numbers) besides its keys.
PlateSweepRequest plate_sweep_request_from_json(const nlohmann::json& body, const Robot& robot);
// The scenario's canonical request with its heights (the cache key).
nlohmann::json canonical_plate_sweep_json(const PlateSweepRequest& request, const std::string& model_id);
// One row per height of a sweep result.
std::string plate_sweep_csv(const nlohmann::json& result);

// The plate-height sweep (`nnm sweep-plate --out`): setup, lowest_palm_z, keeps_mode_distance and one point per height
// (plate_z, above_lowest, hits, energy_lost_per_hit, peak_force, distance_to_mode, final_energy, keeps_mode,
// stop_reason); NaN as null.
nlohmann::json plate_sweep_to_json(const PlateSweepResult& result);
// The `warnings` of a simulation or comparison result: the robot's own and the defaults a simulation takes (what
// `nnm simulate` prints on stderr), as [{"field", "message"}].
nlohmann::json simulation_warnings_json(const Robot& robot);

// One row per frame of a simulation result JSON: t, q_*, qd_*, theta_*, thetad_*, u_*, E, E_d, supplied, d, tcp_x,
// tcp_y, tcp_z, F_z.
std::string simulation_csv(const nlohmann::json& result);

}  // namespace nnm::api
