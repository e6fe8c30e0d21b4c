// POST /api/designs: the spec of `nnm design`; each evaluated setup and each new best candidate is reported as the
// job's progress line (at most every progress interval, as every job's progress).
#include "engine/design/design.hpp"
#include "server/api/design_json.hpp"
#include "server/app/job_kind.hpp"
#include "server/app/request_limits.hpp"

namespace nnm::app {
namespace {

std::string sample_line(const char* what, const DesignSample& s) {
  std::string line = std::string(what) + " setup " + std::to_string(s.index);
  if (s.mode) line += ": generator " + std::to_string(s.mode->generator) + ", " + std::to_string(s.mode->frequency_hz) +
                      " Hz, " + std::to_string(s.mode->direction_error_deg) + " deg off, score " + std::to_string(s.mode->score);
  return line;
}

jobs::JobOutput run_design_job(const Robot& robot, const DesignSpec& spec, jobs::JobContext& context) {
  DesignCallbacks callbacks;
  callbacks.cancel = &context.stop_flag();
  double fraction = 0.0;  // the callbacks run one at a time: on_best before on_progress of the same setup
  callbacks.on_best = [&](const DesignSample& best) { context.progress(fraction, sample_line("new best", best)); };
  callbacks.on_progress = [&](const DesignProgress& p) {
    fraction = static_cast<double>(p.evaluated) / p.budget;
    context.progress(fraction, sample_line("evaluated", *p.sample));
  };
  const DesignResult result = run_design(robot, spec, callbacks);
  const nlohmann::json json = api::design_result_to_json(result, robot);
  return {json.dump(), {{"evaluations", result.evaluations}, {"seconds", result.seconds}, {"found", json["found"]}}};
}

}  // namespace

JobKind design_job_kind() {
  JobKind kind;
  kind.name = "design";
  kind.path = "/api/designs";
  kind.prepare = [](const nlohmann::json& body, const ModelEntry& model, const RequestLimits& limits) {
    DesignSpec spec = api::design_spec_from_json(body, *model.robot);
    spec.threads = limits.threads_per_job;  // not part of the cache key: it changes the speed, not the result
    check_energy(spec.target.energy_J, "target.energy", limits);
    std::shared_ptr<const Robot> robot = model.robot;
    return jobs::JobSpec{"design", cache_key(api::canonical_design_json(spec, model.id), model),
                         [robot, spec](jobs::JobContext& context) { return run_design_job(*robot, spec, context); }};
  };
  kind.csv = [](const nlohmann::json& result) { return api::design_csv(result); };
  return kind;
}

}  // namespace nnm::app
