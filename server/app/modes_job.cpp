// POST /api/modes: the options of `nnm modes`; generator points are streamed as they are found.
#include "engine/common/errors.hpp"
#include "engine/modes/modes.hpp"
#include "engine/modes/equilibrium.hpp"
#include "server/api/modes_json.hpp"
#include "server/app/job_kind.hpp"
#include "server/app/request_limits.hpp"

namespace nnm::app {
namespace {

jobs::JobOutput run_modes(const Robot& robot, const ModesRequest& request, jobs::JobContext& context) {
  ModesCallbacks callbacks;
  callbacks.cancel = &context.stop_flag();
  callbacks.on_point = [&](int generator, const GeneratorPoint& point) {
    context.generator_point(generator, api::generator_point_to_json(point));
  };
  callbacks.on_progress = [&](const ModesProgress& progress) {
    const double fraction = progress.points_budget > 0 ? static_cast<double>(progress.points_done) / progress.points_budget : 0.0;
    context.progress(fraction, "generator " + std::to_string(progress.generator) + ": " + std::to_string(progress.points_done) +
                                   " points, E = " + std::to_string(progress.energy_J) + " J");
  };
  const ModesResult result = compute_modes(robot, request, callbacks);
  const nlohmann::json json = api::modes_result_to_json(result, robot);
  nlohmann::json stops = nlohmann::json::array();
  for (const GeneratorResult& generator : result.generators)
    stops.push_back({{"generator", generator.index}, {"stop_reason", stop_reason_name(generator.stop_reason)},
                     {"points", generator.points.size()}});
  return {json.dump(), {{"points", result.points}, {"seconds", result.seconds}, {"generators", stops}}};
}

}  // namespace

JobKind modes_job_kind() {
  JobKind kind;
  kind.name = "modes";
  kind.path = "/api/modes";
  kind.prepare = [](const nlohmann::json& body, const ModelEntry& model, const RequestLimits& limits) {
    ModesRequest request = api::modes_request_from_json(body, *model.robot);
    request.threads = limits.threads_per_job;  // not part of the cache key: it changes the speed, not the result
    checked_equilibrium(*model.robot, request.setup);  // the equilibrium: 422 now, not a failed job later
    check_energy(request.max_energy_J, "max_energy", limits);
    if (request.max_points > limits.max_points)
      throw InputError("max_points", "is above this server's maximum of " + std::to_string(limits.max_points) +
                                         " (nnm serve --max-points)");
    std::shared_ptr<const Robot> robot = model.robot;
    return jobs::JobSpec{"modes", cache_key(api::canonical_modes_json(request, model.id), model),
                         [robot, request](jobs::JobContext& context) { return run_modes(*robot, request, context); }};
  };
  kind.csv = [](const nlohmann::json& result) { return api::modes_csv(result); };
  return kind;
}

}  // namespace nnm::app
