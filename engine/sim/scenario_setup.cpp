#include "engine/sim/scenario_setup.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "engine/common/errors.hpp"
#include "engine/common/number_text.hpp"
#include "engine/control/motor_pd.hpp"
#include "engine/modes/equilibrium.hpp"
#include "engine/sim/strike_setup.hpp"
#include "engine/sim/study_reference.hpp"

namespace nnm {
namespace {

// A computed orbit matches a requested energy to this relative tolerance (continuation lands on its energy limit up to
// its corrector's accuracy); a request beyond the last point by more is above the branch's reach.
constexpr double kEnergyMatch = 0.02;
// Vertices of the reference orbit for the phase-free distance: chord error (T/M)^2 |q''| / 8, about 1e-6 rad on the
// David-like arm (T < 0.5 s, |q''| < 100 rad/s^2).
constexpr int kOrbitVertices = 1024;
// Generator points per computed branch: enough for continuation to reach the energies a scenario asks for.
constexpr int kModePointBudget = 400;

std::string joules(double energy_J) {
  std::ostringstream out;
  out.precision(4);
  out << energy_J << " J";
  return out.str();
}

Eigen::VectorXd non_negative_or(const Eigen::VectorXd& given, const Eigen::VectorXd& fallback, int n,
                                const std::string& field) {
  if (given.size() == 0) return fallback;
  if (given.size() != n) throw InputError(field, "must have " + std::to_string(n) + " entries");
  if (!given.allFinite()) throw InputError(field, "must be finite");
  if ((given.array() < 0.0).any()) throw InputError(field, "must not be negative");
  return given;
}

void require_positive(double value, const std::string& field) {
  if (!std::isfinite(value)) throw InputError(field, "must be finite");
  if (!(value > 0.0)) throw InputError(field, "must be positive");
}

Eigen::VectorXd spring_torques(const ElasticArm& arm, const Eigen::VectorXd& phi_rad) {
  Eigen::VectorXd tau(arm.dof());
  for (int i = 0; i < arm.dof(); ++i) tau(i) = elastic_torque(arm.elements[i], phi_rad(i));
  return tau;
}

// The motors held at theta_0 by the PD (3), whose static torque there is exactly psi(theta_0 - q_eq) = g(q_eq).
MotorHold hold_at_equilibrium(const ElasticArm& arm, const Equilibrium& eq, const MotorPd& pd) {
  return {pd, eq.theta_rad, spring_torques(arm, eq.theta_rad - eq.q_rad)};
}

// The mode over one period from its Fourier reference (exactly periodic, so the polyline closes).
Eigen::MatrixXd orbit_vertices(const GeneratorPoint& point) {
  const int n = point.fourier.dof();
  Eigen::MatrixXd vertices(n, kOrbitVertices);
  Eigen::MatrixXd derivative(n, 1);
  for (int j = 0; j < kOrbitVertices; ++j) {
    point.fourier.evaluate(point.period_s * j / kOrbitVertices, 0, derivative);
    vertices.col(j) = derivative.col(0);
  }
  return vertices;
}

// ESP and the baseline invert the springs: every joint needs one.
void require_springs(const ElasticArm& arm, const std::string& field) {
  for (int i = 0; i < arm.dof(); ++i)
    if (std::holds_alternative<NoSpringElement>(arm.elements[i]))
      throw InputError(field, "needs an elastic element on every joint to invert; joint '" +
                                  arm.model().bodies[i].joint_name + "' has none");
}

}  // namespace

std::vector<NamedModeTarget> named_mode_targets(const Robot& robot, const SimulationRequest& request) {
  std::vector<NamedModeTarget> named;
  if (request.initial.kind == InitialState::Kind::on_generator)
    named.push_back({NamedModeTarget::Role::initial, request.initial.mode, "initial.on_generator", "initial.energy"});
  if (request.controller.target)
    named.push_back({NamedModeTarget::Role::controller_target, *request.controller.target, "controller.target.generator", "controller.target.energy"});
  if (request.startup && request.startup->target)
    named.push_back({NamedModeTarget::Role::startup_target, *request.startup->target, "startup.target.generator", "startup.target.energy"});
  for (const NamedModeTarget& t : named) {
    if (!(t.target.energy_J > 0.0) || !std::isfinite(t.target.energy_J))
      throw InputError(t.energy_field, "must be a positive number of joules");
    if (t.target.generator < 1 || t.target.generator > robot.dof())
      throw InputError(t.generator_field, "mode " + std::to_string(t.target.generator) +
                                              " does not exist: the model has modes 1.." + std::to_string(robot.dof()));
  }
  return named;
}

std::vector<ModeTarget> modes_needed(const Robot& robot, const SimulationRequest& request) {
  std::vector<ModeTarget> needed;
  for (const NamedModeTarget& t : named_mode_targets(robot, request)) {
    const bool known = std::any_of(needed.begin(), needed.end(), [&](const ModeTarget& m) {
      return m.generator == t.target.generator && m.energy_J == t.target.energy_J;
    });
    if (!known) needed.push_back(t.target);
  }
  return needed;
}

ModesResult compute_needed_modes(const Robot& robot, const SimulationRequest& request,
                                 const std::vector<ModeTarget>& needed, const std::function<bool()>& cancelled) {
  // The continuation polls an atomic; the caller's predicate is asked after each point found.
  std::atomic<bool> stop{false};
  ModesCallbacks callbacks;
  callbacks.cancel = &stop;
  if (cancelled) callbacks.on_point = [&](int, const GeneratorPoint&) { stop = stop || cancelled(); };
  // One continuation per distinct energy: each ends on its energy limit, so the last point is the orbit asked for.
  std::map<double, std::vector<int>> generators_by_energy;
  for (const ModeTarget& target : needed) generators_by_energy[target.energy_J].push_back(target.generator);
  ModesResult all;
  for (const auto& [energy_J, generators] : generators_by_energy) {
    ModesRequest modes;
    modes.setup = request.setup;
    modes.generators = generators;
    modes.max_energy_J = energy_J;
    modes.max_points = kModePointBudget;
    modes.threads = 1;
    ModesResult result = compute_modes(robot, modes, callbacks);
    if (all.generators.empty()) all = std::move(result);
    else for (GeneratorResult& generator : result.generators) all.generators.push_back(std::move(generator));
    if (stop) {
      all.cancelled = true;
      break;
    }
  }
  return all;
}

const GeneratorPoint& mode_point(const ModesResult& modes, const NamedModeTarget& named) {
  const ModeTarget& target = named.target;
  const GeneratorPoint* best = nullptr;
  const GeneratorResult* highest = nullptr;  // the branch that reached furthest, for the error
  for (const GeneratorResult& generator : modes.generators) {
    if (generator.index != target.generator || generator.points.empty()) continue;
    for (const GeneratorPoint& point : generator.points)
      if (!best || std::abs(point.energy_J - target.energy_J) < std::abs(best->energy_J - target.energy_J))
        best = &point;
    if (!highest || generator.points.back().energy_J > highest->points.back().energy_J) highest = &generator;
  }
  if (!best)
    throw InputError(named.generator_field, "generator " + std::to_string(target.generator) + " has no orbits");
  if (std::abs(best->energy_J - target.energy_J) <= kEnergyMatch * target.energy_J) return *best;
  const double reach = highest->points.back().energy_J;
  if (target.energy_J > reach)
    throw InputError(named.energy_field, joules(target.energy_J) + " is above the reach of generator " +
                                             std::to_string(target.generator) + ", which ends at " + joules(reach) +
                                             " (" + stop_reason_name(highest->stop_reason) +
                                             (highest->stop_detail.empty() ? "" : ": " + highest->stop_detail) + ")");
  throw InputError(named.energy_field, "no computed orbit of generator " + std::to_string(target.generator) +
                                           " lies within 2 % of " + joules(target.energy_J) +
                                           " (nearest: " + joules(best->energy_J) + ")");
}

namespace {

PlantParameters plant_parameters(const Robot& robot, const SimulationRequest& request, const Equilibrium& eq) {
  const int n = robot.dof();
  PlantParameters plant;
  plant.motor_inertia_kgm2 = robot.motor_inertia_kgm2;
  plant.motor_friction_Nms_rad = non_negative_or(request.friction.motor_Nms_rad, robot.motor_friction_Nms_rad, n,
                                                 "friction.motor");
  plant.link_friction_Nms_rad = non_negative_or(request.friction.link_Nms_rad, robot.link_friction_Nms_rad, n,
                                                "friction.link");
  plant.plate = request.impacts;
  plant.potential_at_equilibrium_J = eq.potential_J;
  plant.torque_limit_Nm = request.torque_limit_Nm.size() > 0 ? request.torque_limit_Nm : robot.motor_torque_limit_Nm;
  if (plant.torque_limit_Nm.size() == 0)
    plant.torque_limit_Nm = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  return plant;
}

// The orbits the request names: the controller's target (into the scenario), the initial and the start-up one.
struct NamedOrbits {
  std::optional<GeneratorPoint> initial, startup;
};

NamedOrbits resolve_orbits(const Robot& robot, const SimulationRequest& request, const ModesResult& modes,
                           PreparedScenario& s) {
  NamedOrbits orbits;
  for (const NamedModeTarget& named : named_mode_targets(robot, request)) {
    const GeneratorPoint& point = mode_point(modes, named);
    switch (named.role) {
      case NamedModeTarget::Role::initial: orbits.initial = point; break;
      case NamedModeTarget::Role::controller_target: s.target = point; break;
      case NamedModeTarget::Role::startup_target: orbits.startup = point; break;
    }
  }
  s.reference_mode = s.target ? s.target : orbits.initial;
  // E_d is the energy asked for; the orbit found for it lies within the continuation's energy tolerance (0.1 %).
  s.energy_target_J = s.target ? request.controller.target->energy_J : kNoEnergyTarget;
  return orbits;
}

const GeneratorPoint& required_target(const PreparedScenario& s, const char* type) {
  if (!s.target) throw InputError("controller.target", std::string("required by controller type '") + type + "'");
  return *s.target;
}

EspModel esp_model(const PreparedScenario& s) {
  return {s.arm.get(), s.plant.motor_inertia_kgm2, s.plant.motor_friction_Nms_rad, s.plant.link_friction_Nms_rad};
}

// Start-up: ESP regulation from rest at the equilibrium to q+ of its orbit (the target's unless given).
void add_startup_phase(const SimulationRequest& request, const std::optional<GeneratorPoint>& startup_orbit,
                       PreparedScenario& s) {
  const StartupParams& startup = *request.startup;
  if (request.initial.kind != InitialState::Kind::equilibrium)
    throw InputError("initial", "a start-up begins at rest at the equilibrium: use {\"at\": \"equilibrium\"}");
  const GeneratorPoint& start = startup_orbit ? *startup_orbit : required_target(s, "startup");
  require_springs(*s.arm, "startup");
  s.phases.push_back(
      {Startup(esp_model(s), startup.gains, SmoothRamp{s.equilibrium.q_rad, start.q_plus_rad, startup.ramp_time_s}),
       0.0, "startup"});
}

// The controller of each ControllerParams alternative: one overload each, so std::visit fails to compile without one.
class ControllerBuilder {
 public:
  ControllerBuilder(const ControllerSpec& spec, const PreparedScenario& s, MotorPd pd, bool after_startup)
      : spec_(spec), s_(s), arm_(*s.arm), eq_(s.equilibrium), pd_(std::move(pd)), after_startup_(after_startup) {}

  Controller operator()(const FreeReleaseParams& params) const {
    if (!std::isfinite(params.link_damping_Nms_rad)) throw InputError("controller.d", "must be finite");
    return FreeRelease(params.link_damping_Nms_rad, motor_hold(params.motor_hold));
  }

  Controller operator()(const LinkDampingRegulationParams& params) const {
    require_positive(params.gain_K_E_Nms_rad, "controller.K_E");
    required_target(s_, params.kType);
    return LinkDampingRegulation(params.gain_K_E_Nms_rad, s_.energy_target_J, motor_hold(params.motor_hold));
  }

  Controller operator()(const PdHoldParams&) const {
    if (spec_.hold_theta_d_rad.empty()) return PdHold(hold_at_equilibrium(arm_, eq_, pd_));
    const int n = arm_.dof();
    if (static_cast<int>(spec_.hold_theta_d_rad.size()) != n)
      throw InputError("controller.theta_d_deg", "must have " + std::to_string(n) + " entries");
    const Eigen::VectorXd theta_d = Eigen::Map<const Eigen::VectorXd>(spec_.hold_theta_d_rad.data(), n);
    const Equilibrium held = equilibrium_from_motors(arm_, theta_d, "controller.theta_d_deg");
    return PdHold(MotorHold{pd_, theta_d, spring_torques(arm_, theta_d - held.q_rad)});
  }

  Controller operator()(const EnergyPumpingParams& params) const {
    const GeneratorPoint& target = required_target(s_, params.kType);
    const double eps = params.eps ? *params.eps : 0.2 / std::min(s_.energy_target_J, 1.0);
    require_positive(eps, "controller.eps");
    const Eigen::VectorXd dq_rad = 0.5 * (target.q_plus_rad - target.q_minus_rad);
    const double v_s = params.velocity_scale_rad2_s
                           ? *params.velocity_scale_rad2_s
                           : (dq_rad.transpose() * target.orbit.qd_rad_s).cwiseAbs().maxCoeff();
    require_positive(v_s, "controller.v_s");
    EnergyPumping pumping(eps, v_s, s_.energy_target_J, dq_rad, eq_.theta_rad,
                          static_torque_about(arm_, eq_.q_rad, eq_.theta_rad), pd_);
    if (s_.strike_learning) pumping.learn_strike_point(s_.strike_learning);
    return pumping;
  }

  Controller operator()(const EspTrackingParams& params) const {
    const GeneratorPoint& target = required_target(s_, params.kType);
    require_springs(arm_, "controller.type");
    return EspTracking(esp_model(s_), params.gains, esp_reference(params, target));
  }

  Controller operator()(const EspDampingRegulationParams& params) const {
    required_target(s_, params.kType);
    require_positive(params.gain_K_E_Nms_rad, "controller.K_E");
    require_springs(arm_, "controller.type");
    return EspDampingRegulation(esp_model(s_), params.gains, params.gain_K_E_Nms_rad, s_.energy_target_J, eq_.q_rad);
  }

  Controller operator()(const NonModalParams& params) const {
    const GeneratorPoint& target = required_target(s_, params.kType);
    require_springs(arm_, "controller.type");
    return NonModal(&arm_, target.q_plus_rad, target.q_minus_rad, target.period_s, pd_, s_.plant.motor_inertia_kgm2,
                    s_.plant.motor_friction_Nms_rad, s_.plant.link_friction_Nms_rad);
  }

 private:
  EspReference esp_reference(const EspTrackingParams& params, const GeneratorPoint& target) const {
    switch (params.reference) {
      case EspReferenceKind::fourier: return target.fourier;
      case EspReferenceKind::seamed: return study_esp_reference(arm_, eq_.theta_rad, target, params.reference_step_s);
    }
    return target.fourier;
  }

  std::optional<MotorHold> motor_hold(MotorHoldKind kind) const {
    switch (kind) {
      case MotorHoldKind::locked:
        if (after_startup_)
          throw InputError("controller.motor_hold",
                           "must be \"pd\" after a start-up: the motors return to theta_0 by the PD");
        return std::nullopt;
      case MotorHoldKind::pd: return hold_at_equilibrium(arm_, eq_, pd_);
    }
    return std::nullopt;
  }

  const ControllerSpec& spec_;
  const PreparedScenario& s_;
  const ElasticArm& arm_;
  const Equilibrium& eq_;
  MotorPd pd_;
  bool after_startup_;
};

// At rest, motors at theta_0, at the equilibrium or at q+ of the initial orbit; and the set-up for displays.
void set_initial_state(const SimulationRequest& request, const std::optional<GeneratorPoint>& initial_orbit,
                       PreparedScenario& s) {
  const Equilibrium& eq = s.equilibrium;
  const int n = static_cast<int>(eq.q_rad.size());
  const StateLayout layout{n};
  s.x0 = Eigen::VectorXd::Zero(layout.size());
  s.x0.segment(layout.q(), n) = initial_orbit ? initial_orbit->q_plus_rad : eq.q_rad;
  s.x0.segment(layout.theta(), n) = eq.theta_rad;
  s.setup.q_eq_rad = eq.q_rad;
  s.setup.theta_0_rad = eq.theta_rad;
  if (!s.reference_mode) return;
  s.orbit_vertices_rad = orbit_vertices(*s.reference_mode);
  s.setup.has_target = s.target.has_value();
  s.setup.target = {s.target ? request.controller.target->generator : request.initial.mode.generator,
                    s.reference_mode->energy_J};
  s.setup.target_period_s = s.reference_mode->period_s;
  s.setup.q_plus_rad = s.reference_mode->q_plus_rad;
  s.setup.q_minus_rad = s.reference_mode->q_minus_rad;
}

// A palm that starts inside the plate meets a push from t = 0 that no impact caused.
void check_palm_starts_outside_plate(const PreparedScenario& s, const ImpactParams& plate) {
  const int n = s.arm->dof();
  const StateLayout layout{n};
  Data data(s.arm->model());
  PlateContact<double> contact;
  plate_contact(s.arm->model(), data, s.arm->robot.tcp_frame, plate, s.x0.segment(layout.q(), n), Eigen::VectorXd::Zero(n),
                false, contact);
  if (contact.distance_m < 0.0)
    throw InputError(plate.oriented ? "impacts.point" : "impacts.z",
                     "the palm starts " + number_text(-contact.distance_m) +
                         " m inside the plate (its initial state at t = 0): place the plate beyond the palm");
}

}  // namespace

PreparedScenario prepare_scenario(const Robot& robot, const SimulationRequest& request, const ModesResult& modes) {
  PreparedScenario s;
  s.arm = std::make_unique<ElasticArm>(make_elastic_arm(robot, request.setup.sigma_rad));
  s.equilibrium = resolve_equilibrium(*s.arm, request.setup);
  s.plant = plant_parameters(robot, request, s.equilibrium);
  const NamedOrbits orbits = resolve_orbits(robot, request, modes, s);
  const bool has_startup = request.startup.has_value();
  if (has_startup) add_startup_phase(request, orbits.startup, s);
  const ControllerSpec& spec = request.controller;
  const MotorPd pd = motor_pd_with_gains(robot, spec.motor_kp_Nm_rad, spec.motor_kd_Nms_rad, "controller");
  if (const auto* pumping = std::get_if<EnergyPumpingParams>(&spec.params); pumping && pumping->strike)
    s.strike_learning = make_strike_learning(*s.arm, s.equilibrium, *s.plant.plate, required_target(s, pumping->kType),
                                             modes.linear_modes.front().omega_rad_s, *pumping->strike);
  Controller controller = std::visit(ControllerBuilder(spec, s, pd, has_startup), spec.params);
  s.phases.push_back({std::move(controller), has_startup ? request.startup->switch_time_s : 0.0,
                      controller_type_name(spec.params)});
  set_initial_state(request, orbits.initial, s);
  if (s.plant.plate) check_palm_starts_outside_plate(s, *s.plant.plate);
  return s;
}

}  // namespace nnm
