// POST /api/comparisons: the study's comparison of `nnm compare` (EP, ESP tracking, non-modal baseline).
#include "engine/sim/compare.hpp"
#include "engine/sim/request_checks.hpp"
#include "server/api/comparison_json.hpp"
#include "server/app/job_kind.hpp"
#include "server/app/request_limits.hpp"

namespace nnm::app {

JobKind comparison_job_kind() {
  JobKind kind;
  kind.name = "comparison";
  kind.path = "/api/comparisons";
  kind.prepare = [](const nlohmann::json& body, const ModelEntry& model, const RequestLimits& limits) {
    const ComparisonRequest request = api::comparison_request_from_json(body, *model.robot);
    check_energy(request.target.energy_J, "energy", limits);
    // Three simulations of this duration: each within the limit.
    check_duration(request.duration_s, limits);
    check_comparison(*model.robot, request);  // 422 now rather than a failed job later
    std::shared_ptr<const Robot> robot = model.robot;
    return jobs::JobSpec{"comparison", cache_key(api::canonical_comparison_json(request, model.id), model),
                         [robot, request](jobs::JobContext& context) {
                           SimulationCallbacks callbacks;
                           callbacks.on_progress = [&](double fraction, const std::string& message) {
                             context.progress(fraction, message);
                           };
                           callbacks.cancelled = [&] { return context.stop_requested(); };
                           const nlohmann::json json = api::comparison_result_to_json(compare(*robot, request, callbacks), *robot);
                           return jobs::JobOutput{json.dump(), json.value("rows", nlohmann::json())};
                         }};
  };
  kind.csv = [](const nlohmann::json& result) { return api::comparison_csv(result); };
  return kind;
}

}  // namespace nnm::app
