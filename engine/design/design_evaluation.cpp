#include "engine/design/design_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "engine/common/angles.hpp"
#include "engine/common/errors.hpp"
#include "engine/dynamics/kinematics.hpp"
#include "engine/modes/equilibrium.hpp"
#include "engine/modes/linear_modes.hpp"
#include "engine/modes/locked_motor_arm.hpp"

namespace nnm {
namespace {

std::vector<int> considered_generators(const DesignTarget& target, int dof) {
  if (!target.generators.empty()) return target.generators;
  std::vector<int> all;
  for (int k = 1; k <= dof; ++k) all.push_back(k);
  return all;
}

}  // namespace

void judge(const DesignTarget& target, DesignEvaluation& e) {
  DesignTerms& t = e.terms;
  t = DesignTerms{};
  if (target.frequency_hz) t.frequency = (e.frequency_hz - *target.frequency_hz) / *target.frequency_hz;
  if (target.palm_direction_W) {
    // A palm that does not move has no direction: the worst error, 90 deg.
    const double cosine = e.stroke_m > 0.0 ? std::abs(e.palm_direction_W.dot(target.palm_direction_W->stableNormalized())) : 0.0;
    t.direction_rad = std::acos(std::min(cosine, 1.0));
    e.direction_error_deg = t.direction_rad * kDegPerRad;
  }
  if (target.min_stroke_m) t.stroke = std::max(0.0, 1.0 - e.stroke_m / *target.min_stroke_m);
  t.straightness = 1.0 - e.straightness;
  if (target.stable) t.stable = e.stable == *target.stable ? 0.0 : 1.0;
  const DesignWeights& w = target.weights;
  e.score = w.frequency * t.frequency * t.frequency + w.direction * t.direction_rad * t.direction_rad +
            w.stroke * t.stroke * t.stroke + w.straightness * t.straightness * t.straightness +
            w.stable * t.stable * t.stable;
}

std::vector<DesignEvaluation> screen_setup(const Robot& robot, const DesignTarget& target, DesignSetup& setup) {
  auto arm = std::make_shared<const ElasticArm>(make_elastic_arm(robot, setup.request.sigma_rad));
  const Equilibrium& eq = setup.equilibrium.emplace(resolve_equilibrium(*arm, setup.request));
  LockedMotorArm system(arm, eq.theta_rad);
  const std::vector<LinearMode> modes = linear_modes(system, eq.q_rad);
  Data data(robot.rigid);
  const Eigen::MatrixXd J_v = robot.tcp_frame >= 0
                                  ? Eigen::MatrixXd(frame_jacobian<double>(robot.rigid, data, eq.q_rad, robot.tcp_frame).topRows(3))
                                  : Eigen::MatrixXd::Zero(3, robot.dof());
  std::vector<DesignEvaluation> out;
  for (int k : considered_generators(target, robot.dof())) {
    const LinearMode& mode = modes[k - 1];
    DesignEvaluation e;
    e.generator = k;
    e.energy_J = target.energy_J;
    e.frequency_hz = mode.frequency_hz;
    const Eigen::Vector3d v_palm = J_v * mode.shape;  // palm velocity per unit modal velocity
    const double amplitude = std::sqrt(2.0 * target.energy_J) / mode.omega_rad_s;
    e.stroke_m = 2.0 * amplitude * v_palm.norm();
    if (e.stroke_m > 0.0) e.palm_direction_W = v_palm.normalized();
    e.stable = true;  // a linear mode of a strict minimum is stable
    judge(target, e);
    out.push_back(e);
  }
  return out;
}

ModesRequest design_modes_request(const DesignSetup& setup, int generator, double energy_J) {
  ModesRequest request;
  request.setup = setup.request;
  request.generators = {generator};
  request.max_energy_J = energy_J;
  request.threads = 1;  // the design spreads setups over the cores
  return request;
}

std::variant<DesignEvaluation, std::string> continue_setup(const Robot& robot, const DesignTarget& target,
                                                           DesignSetup& setup, int generator,
                                                           const std::atomic<bool>* cancel) {
  ModesCallbacks callbacks;
  callbacks.cancel = cancel;
  ModesResult modes;
  try {
    modes = compute_modes(robot, design_modes_request(setup, generator, target.energy_J), callbacks);
  } catch (const InputError& e) {
    return "no equilibrium: " + std::string(e.what());
  }
  setup.equilibrium = modes.equilibrium;
  const GeneratorResult& g = modes.generators.front();
  if (g.stop_reason != StopReason::energy_limit || g.points.empty())
    return "generator " + std::to_string(generator) + " does not reach " + std::to_string(target.energy_J) +
           " J: " + g.stop_detail;
  const GeneratorPoint& p = g.points.back();
  DesignEvaluation e;
  e.generator = generator;
  e.nonlinear = true;
  e.energy_J = p.energy_J;
  e.frequency_hz = p.frequency_hz;
  e.stable = p.stable;
  const Eigen::MatrixXd& palm = p.orbit.p_WTcp_m;
  if (palm.cols() >= 2) {
    const Eigen::Vector3d chord = palm.col(palm.cols() - 1) - palm.col(0);
    double path_m = 0.0;
    for (Eigen::Index j = 1; j < palm.cols(); ++j) path_m += (palm.col(j) - palm.col(j - 1)).norm();
    e.stroke_m = chord.norm();
    e.straightness = path_m > 0.0 ? e.stroke_m / path_m : 1.0;
    if (e.stroke_m > 0.0) e.palm_direction_W = chord / e.stroke_m;
  }
  judge(target, e);
  return e;
}

}  // namespace nnm
