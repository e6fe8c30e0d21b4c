// POST /api/plate_sweeps: the plate-height sweep of `nnm sweep-plate` (energy lost per hit, peak force, mode kept).
#include "engine/sim/plate_sweep.hpp"
#include "server/api/simulation_json.hpp"
#include "server/app/job_kind.hpp"
#include "server/app/request_limits.hpp"

namespace nnm::app {

JobKind plate_sweep_job_kind() {
  JobKind kind;
  kind.name = "plate_sweep";
  kind.path = "/api/plate_sweeps";
  kind.prepare = [](const nlohmann::json& body, const ModelEntry& model, const RequestLimits& limits) {
    PlateSweepRequest request = api::plate_sweep_request_from_json(body, *model.robot);
    // One run per height, each within the simulation limits (the sweep takes that many times as long).
    check_simulation_limits(request.scenario, limits);
    check_plate_sweep_request(*model.robot, request);  // 422 now rather than a failed job later
    std::shared_ptr<const Robot> robot = model.robot;
    return jobs::JobSpec{"plate_sweep", cache_key(api::canonical_plate_sweep_json(request, model.id), model),
                         [robot, request](jobs::JobContext& context) {
                           SimulationCallbacks callbacks;
                           callbacks.on_progress = [&](double fraction, const std::string& message) {
                             context.progress(fraction, message);
                           };
                           callbacks.cancelled = [&] { return context.stop_requested(); };
                           const nlohmann::json json = api::plate_sweep_to_json(sweep_plate(*robot, request, callbacks));
                           return jobs::JobOutput{json.dump(), json.value("points", nlohmann::json())};
                         }};
  };
  kind.csv = [](const nlohmann::json& result) { return api::plate_sweep_csv(result); };
  return kind;
}

}  // namespace nnm::app
