// POST /api/simulations: the scenario of `nnm simulate`, streamed as pose frames while it computes.
#include <algorithm>

#include "engine/sim/request_checks.hpp"
#include "engine/sim/simulate.hpp"
#include "server/api/simulation_json.hpp"
#include "server/app/request_limits.hpp"
#include "server/ws/pose_frame.hpp"

namespace nnm::app {
namespace {

// Pose frames are streamed at the result's sample rate, up to what a subscriber may ask for (rate_hz <= 1000).
constexpr double kMaxStreamRateHz = 1000.0;

jobs::JobOutput run_simulation(const Robot& robot, const SimulationRequest& request, jobs::JobContext& context) {
  SimulationCallbacks callbacks;
  callbacks.frame_rate_Hz = std::min(request.sample_rate_Hz, kMaxStreamRateHz);
  std::uint32_t index = 0;
  const auto job = static_cast<std::uint32_t>(context.job());
  callbacks.on_frame = [&](const SimulationFrame& frame) {
    ws::PoseFrame pose{job, index++, frame.t_s, frame.q_rad, frame.theta_rad, frame.energy_J, frame.energy_target_J,
                       frame.p_WTcp_W, frame.contact_force_N};
    context.frame(frame.t_s, ws::encode_pose_frame(pose));
  };
  callbacks.on_progress = [&](double fraction, const std::string& message) { context.progress(fraction, message); };
  callbacks.cancelled = [&] { return context.stop_requested(); };
  const SimulationResult result = simulate(robot, request, callbacks);
  const nlohmann::json json = api::simulation_result_to_json(result, robot);
  nlohmann::json metrics = json.value("metrics", nlohmann::json());
  return {json.dump(), metrics};
}

}  // namespace

JobKind simulation_job_kind() {
  JobKind kind;
  kind.name = "simulation";
  kind.path = "/api/simulations";
  kind.prepare = [](const nlohmann::json& body, const ModelEntry& model, const RequestLimits& limits) {
    const SimulationRequest request = api::simulation_request_from_json(body, *model.robot);
    check_simulation_limits(request, limits);
    check_simulation_request(*model.robot, request);  // 422 now rather than a failed job later
    std::shared_ptr<const Robot> robot = model.robot;
    return jobs::JobSpec{"simulation", cache_key(api::canonical_simulation_json(request, model.id), model),
                         [robot, request](jobs::JobContext& context) { return run_simulation(*robot, request, context); }};
  };
  kind.csv = [](const nlohmann::json& result) { return api::simulation_csv(result); };
  return kind;
}

}  // namespace nnm::app
