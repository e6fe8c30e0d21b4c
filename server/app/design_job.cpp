// POST /api/designs: the spec of `nnm design`; every evaluated setup is streamed as a design_sample message (new_best
// on those that improve the best candidate), and the latest one is the job's progress line.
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

// The result keeps the spec as posted, so that a stored design reopens with its form filled in any browser.
jobs::JobOutput run_design_job(const Robot& robot, const DesignSpec& spec, const nlohmann::json& body,
                               jobs::JobContext& context) {
  DesignCallbacks callbacks;
  callbacks.cancel = &context.stop_flag();
  bool new_best = false;  // the callbacks run one at a time: on_best before on_progress of the same setup
  callbacks.on_best = [&](const DesignSample&) { new_best = true; };
  callbacks.on_progress = [&](const DesignProgress& p) {
    context.design_sample(api::design_sample_to_json(*p.sample), new_best);
    context.progress(static_cast<double>(p.evaluated) / p.budget, sample_line(new_best ? "new best" : "evaluated", *p.sample));
    new_best = false;
  };
  const DesignResult result = run_design(robot, spec, callbacks);
  // A cancel drops it (a large sample's JSON held the worker for seconds); a shutdown keeps what was computed.
  if (context.stop_requested() && !context.partial_result_kept()) return {};
  nlohmann::json json = api::design_result_to_json(result, robot);
  json["spec"] = body;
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
                         [robot, spec, body](jobs::JobContext& context) {
                           return run_design_job(*robot, spec, body, context);
                         }};
  };
  kind.csv = [](const nlohmann::json& result) { return api::design_csv(result); };
  return kind;
}

}  // namespace nnm::app
