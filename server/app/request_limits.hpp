#pragma once
// Checks of engine requests against the server's RequestLimits; InputError (422 out_of_range) naming the field.
#include <string>

#include "engine/sim/simulate.hpp"
#include "server/app/job_kind.hpp"

namespace nnm::app {

// 0 <= energy_J <= limits.max_energy_J.
void check_energy(double energy_J, const std::string& field, const RequestLimits& limits);
// 0 < duration_s <= limits.max_duration_s.
void check_duration(double duration_s, const RequestLimits& limits);

// The duration and every mode energy of a simulation (initial, controller target, start-up target) within the limits;
// simulations and plate sweeps alike.
void check_simulation_limits(const SimulationRequest& request, const RequestLimits& limits);

// The cache key of a request: its canonical JSON and the model's fingerprint (an edited model file is a new request).
std::string cache_key(const nlohmann::json& canonical_request, const ModelEntry& model);

}  // namespace nnm::app
