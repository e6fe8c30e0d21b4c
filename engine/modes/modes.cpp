#include "engine/modes/modes.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>

#include "engine/common/errors.hpp"
#include "engine/common/number_text.hpp"
#include "engine/modes/equilibrium.hpp"
#include "engine/modes/generator.hpp"
#include "engine/modes/linear_modes.hpp"
#include "engine/modes/locked_motor_arm.hpp"

namespace nnm {

const char* stop_reason_name(StopReason reason) {
  switch (reason) {
    case StopReason::energy_limit: return "energy_limit";
    case StopReason::joint_limit: return "joint_limit";
    case StopReason::deflection_bound: return "deflection_bound";
    case StopReason::point_budget: return "point_budget";
    case StopReason::min_step: return "min_step";
    case StopReason::branch_point: return "branch_point";
    case StopReason::closed_curve: return "closed_curve";
    case StopReason::cancelled: return "cancelled";
  }
  return "unknown";
}

const char* branch_point_action_name(BranchPointAction action) {
  switch (action) {
    case BranchPointAction::continue_through: return "continue";
    case BranchPointAction::stop: return "stop";
    case BranchPointAction::switch_branch: return "switch";
  }
  return "unknown";
}

void check_mode_energy(double energy_J, const std::string& field) {
  if (!(energy_J >= kMinModeEnergyJ) || !std::isfinite(energy_J))
    throw InputError(field, "must be positive, at least " + number_text(kMinModeEnergyJ) + " J, not " +
                                given_number_text(energy_J));
}

namespace {

// The setup is resolve_equilibrium's check.
void validate(const Robot& robot, const ModesRequest& request) {
  for (int k : request.generators)
    if (k < 1 || k > robot.dof())
      throw InputError("generators", "mode " + std::to_string(k) + " does not exist (1.." + std::to_string(robot.dof()) + ")");
  check_mode_energy(request.max_energy_J, "max_energy");
  if (request.max_points < 1) throw InputError("max_points", "must be at least 1");
  if (request.orbit_samples < 3 || request.orbit_samples % 2 == 0)
    throw InputError("orbit_samples", "must be odd and at least 3");
}

OrbitBounds orbit_bounds(const ElasticArm& arm, const Equilibrium& eq) {
  const int n = arm.dof();
  OrbitBounds b;
  b.q_lower_rad.resize(n), b.q_upper_rad.resize(n), b.phi_lower_rad.resize(n), b.phi_upper_rad.resize(n);
  for (int i = 0; i < n; ++i) {
    const Body& body = arm.model().bodies[i];
    b.q_lower_rad(i) = body.lower;
    b.q_upper_rad(i) = body.upper;
    b.phi_lower_rad(i) = arm.deflection_bounds[i].lower_rad;
    b.phi_upper_rad(i) = arm.deflection_bounds[i].upper_rad;
    b.joint_names.push_back(body.joint_name);
  }
  b.theta0_rad = eq.theta_rad;
  return b;
}

}  // namespace

ModesResult compute_modes(const Robot& robot, const ModesRequest& request, const ModesCallbacks& callbacks) {
  const auto start = std::chrono::steady_clock::now();
  validate(robot, request);
  auto arm = std::make_shared<const ElasticArm>(make_elastic_arm(robot, request.setup.sigma_rad));
  ModesResult result;
  result.equilibrium = resolve_equilibrium(*arm, request.setup);
  result.deflection_bounds = arm->deflection_bounds;
  LockedMotorArm system(arm, result.equilibrium.theta_rad);
  result.linear_modes = linear_modes(system, result.equilibrium.q_rad);

  std::vector<int> modes = request.generators;
  if (modes.empty())
    for (int k = 1; k <= robot.dof(); ++k) modes.push_back(k);
  result.generators.resize(modes.size());

  GeneratorSetup base;
  base.q_eq_rad = result.equilibrium.q_rad;
  base.potential_eq_J = result.equilibrium.potential_J;
  base.bounds = orbit_bounds(*arm, result.equilibrium);
  base.max_energy_J = request.max_energy_J;
  base.max_points = request.max_points;
  base.orbit_samples = request.orbit_samples;
  base.options = request.continuation;

  // Workers take generators from a shared counter; callbacks run one at a time under a mutex.
  std::mutex callback_mutex;
  int points_done = 0;
  const int points_budget = request.max_points * static_cast<int>(modes.size());
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  auto work = [&] {
    try {
      std::unique_ptr<ConservativeSystem> own = system.clone();
      for (std::size_t g = next++; g < modes.size(); g = next++) {
        GeneratorSetup setup = base;
        setup.mode = result.linear_modes[modes[g] - 1];
        auto on_point = [&, k = modes[g]](const GeneratorPoint& point) {
          std::lock_guard<std::mutex> lock(callback_mutex);
          ++points_done;
          if (callbacks.on_point) callbacks.on_point(k, point);
          if (callbacks.on_progress) callbacks.on_progress({k, points_done, points_budget, point.energy_J});
        };
        result.generators[g] = trace_generator(*own, setup, on_point, callbacks.cancel);
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(callback_mutex);
      if (!failure) failure = std::current_exception();
    }
  };
  const unsigned hardware = std::max(1u, std::thread::hardware_concurrency());
  const int threads = std::min<int>(request.threads > 0 ? request.threads : static_cast<int>(hardware),
                                    static_cast<int>(modes.size()));
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(work);
  work();
  for (std::thread& thread : pool) thread.join();
  if (failure) std::rethrow_exception(failure);

  for (const GeneratorResult& g : result.generators) {
    result.points += static_cast<int>(g.points.size());
    if (g.stop_reason == StopReason::cancelled) result.cancelled = true;
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace nnm
