#include "server/app/request_limits.hpp"

#include "engine/common/errors.hpp"
#include "engine/common/number_text.hpp"

namespace nnm::app {

void check_energy(double energy_J, const std::string& field, const RequestLimits& limits) {
  if (energy_J < 0.0) throw InputError(field, "must not be negative");
  if (energy_J > limits.max_energy_J)
    throw InputError(field, "is above this server's maximum of " + number_text(limits.max_energy_J) + " J (nnm serve --max-energy)");
}

void check_duration(double duration_s, const RequestLimits& limits) {
  if (!(duration_s > 0.0)) throw InputError("duration", "must be positive");
  if (duration_s > limits.max_duration_s)
    throw InputError("duration", "is above this server's maximum of " + number_text(limits.max_duration_s) + " s (nnm serve --max-duration)");
}

void check_simulation_limits(const SimulationRequest& request, const RequestLimits& limits) {
  check_duration(request.duration_s, limits);
  if (request.initial.kind == InitialState::Kind::on_generator) check_energy(request.initial.mode.energy_J, "initial.energy", limits);
  if (request.controller.target) check_energy(request.controller.target->energy_J, "controller.target.energy", limits);
  if (request.startup && request.startup->target) check_energy(request.startup->target->energy_J, "startup.target.energy", limits);
}

std::string cache_key(const nlohmann::json& canonical_request, const ModelEntry& model) {
  return nlohmann::json({{"model_fingerprint", model.fingerprint}, {"request", canonical_request}}).dump();
}

}  // namespace nnm::app
