#include "engine/sim/request_checks.hpp"

#include <cmath>

#include "engine/common/errors.hpp"
#include "engine/common/number_text.hpp"
#include "engine/common/range_check.hpp"
#include "engine/modes/equilibrium.hpp"
#include "engine/sim/scenario_setup.hpp"

namespace nnm {
namespace {

using B = ScenarioBounds;

// 0 < value <= highest.
void check_positive_up_to(double value, double highest, const std::string& field, const std::string& unit) {
  if (!std::isfinite(value)) throw InputError(field, "must be finite");
  if (!(value > 0.0 && value <= highest))
    throw InputError(field, "must be positive and at most " + number_text(highest) + unit + ", not " + given_number_text(value));
}

// Empty (the model's values) or n entries within 0 .. highest.
void check_joint_values(const Eigen::Ref<const Eigen::VectorXd>& values, int n, double highest, const std::string& field,
                        const std::string& unit) {
  if (values.size() == 0) return;
  if (values.size() != n) throw InputError(field, "must have " + std::to_string(n) + " entries");
  for (Eigen::Index i = 0; i < n; ++i) check_within(values(i), 0.0, highest, field, unit);
}

void check_joint_values(const std::vector<double>& values, int n, double highest, const std::string& field,
                        const std::string& unit) {
  check_joint_values(Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size())), n,
                     highest, field, unit);
}

void check_timing(double duration_s, double sample_rate_Hz) {
  check_positive_up_to(duration_s, B::max_duration_s, "duration", " s");
  check_within(sample_rate_Hz, B::min_sample_rate_Hz, B::max_sample_rate_Hz, "sample_rate", " Hz");
  if (duration_s * sample_rate_Hz > B::max_frames)
    throw InputError("sample_rate", number_text(duration_s * sample_rate_Hz) + " frames (duration times sample_rate) " +
                                        "are more than the " + number_text(B::max_frames) +
                                        " a result may hold: lower the rate or the duration");
}

// The integrator takes at least duration / max_step steps.
void check_step_budget(double duration_s, const IntegratorSettings& integrator) {
  const double steps = duration_s / integrator.max_step_s;
  if (steps > B::max_steps)
    throw InputError("integrator.max_step", "duration / max_step = " + number_text(steps) + " steps, more than the " +
                                                number_text(B::max_steps) +
                                                " a run may take: raise max_step or shorten the duration");
}

void check_esp_gains(const EspGains& gains, const std::string& path) {
  check_within(gains.link_damping_Nms_rad, 0.0, B::max_damping_gain_Nms_rad, path + ".D", " N m s/rad");
  check_within(gains.motor_stiffness_Nm_rad, 0.0, B::max_stiffness_gain_Nm_rad, path + ".K_theta", " N m/rad");
  check_within(gains.motor_damping_Nms_rad, 0.0, B::max_damping_gain_Nms_rad, path + ".D_theta", " N m s/rad");
}

// Below 0.1 ms a period's samples (5 derivatives) would take megabytes; above 0.1 s no mode is sampled.
void check_reference_step(double step_s, const std::string& field) { check_within(step_s, 1e-4, 0.1, field, " s"); }

// One overload per controller: a new controller without its checks does not compile.
struct ControllerParameterChecks {
  void operator()(const FreeReleaseParams& p) const {
    check_within(p.link_damping_Nms_rad, -B::max_link_damping_Nms_rad, B::max_link_damping_Nms_rad, "controller.d",
                 " N m s/rad");
  }
  void operator()(const LinkDampingRegulationParams& p) const {
    check_positive_up_to(p.gain_K_E_Nms_rad, B::max_link_damping_Nms_rad, "controller.K_E", " N m s/rad");
  }
  void operator()(const PdHoldParams&) const {}
  void operator()(const EnergyPumpingParams& p) const {
    if (p.eps) check_positive_up_to(*p.eps, B::max_eps, "controller.eps", "");
    if (p.velocity_scale_rad2_s)
      check_positive_up_to(*p.velocity_scale_rad2_s, B::max_velocity_scale_rad2_s, "controller.v_s", " rad^2/s");
  }
  void operator()(const EspTrackingParams& p) const {
    check_esp_gains(p.gains, "controller");
    check_reference_step(p.reference_step_s, "controller.reference_step");
  }
  void operator()(const NonModalParams&) const {}
  void operator()(const EspDampingRegulationParams& p) const {
    check_positive_up_to(p.gain_K_E_Nms_rad, B::max_damping_gain_Nms_rad, "controller.K_E", " N m s/rad");
    check_esp_gains(p.gains, "controller");
  }
};

void check_controller(const ControllerSpec& spec, int n) {
  std::visit(ControllerParameterChecks{}, spec.params);
  const bool needs_target = std::visit([](const auto& p) { return p.kNeedsTarget; }, spec.params);
  if (needs_target && !spec.target)
    throw InputError("controller.target", "missing: controller type '" + std::string(controller_type_name(spec.params)) +
                                              "' needs a target mode {\"generator\": k, \"energy\": J}");
  check_joint_values(spec.motor_kp_Nm_rad, n, B::max_stiffness_gain_Nm_rad, "controller.kp", " N m/rad");
  check_joint_values(spec.motor_kd_Nms_rad, n, B::max_damping_gain_Nms_rad, "controller.kd", " N m s/rad");
}

// Empty (the model's) or n limits, each > 0 (infinite: unlimited).
void check_torque_limits(const Eigen::VectorXd& limits_Nm, int n) {
  if (limits_Nm.size() == 0) return;
  if (limits_Nm.size() != n) throw InputError("torque_limit_Nm", "must have " + std::to_string(n) + " entries");
  for (Eigen::Index i = 0; i < n; ++i)
    if (!(limits_Nm(i) > 0.0)) throw InputError("torque_limit_Nm", "must be positive, not " + number_text(limits_Nm(i)));
}

void check_startup(const StartupParams& startup, const ControllerSpec& controller) {
  check_positive_up_to(startup.ramp_time_s, B::max_duration_s, "startup.ramp_time", " s");
  check_positive_up_to(startup.switch_time_s, B::max_duration_s, "startup.switch_time", " s");
  if (startup.switch_time_s < startup.ramp_time_s)
    throw InputError("startup.switch_time", "must not come before the end of the ramp: switch_time " +
                                                number_text(startup.switch_time_s) + " s < ramp_time " +
                                                number_text(startup.ramp_time_s) + " s");
  if (!startup.target && !controller.target)
    throw InputError("startup.target", "missing: the start-up runs to a mode's orbit: give startup.target or "
                                       "controller.target");
  check_esp_gains(startup.gains, "startup");
}

void check_metric_windows(const MetricWindows& windows) {
  check_within(windows.settle_time_s, 0.0, B::max_duration_s, "metrics.settle_time", " s");
  check_within(windows.power_start_s, 0.0, B::max_duration_s, "metrics.power_window", " s");
  check_within(windows.power_end_s, 0.0, B::max_duration_s, "metrics.power_window", " s");
  if (!(windows.power_start_s < windows.power_end_s))
    throw InputError("metrics.power_window", "must be [t0, t1] with 0 <= t0 < t1");
}

void check_integrator(const IntegratorSettings& integrator) {
  check_within(integrator.relative_tolerance, B::min_rtol, B::max_rtol, "integrator.rtol", "");
  check_within(integrator.absolute_tolerance, B::min_atol, B::max_atol, "integrator.atol", "");
  check_within(integrator.max_step_s, B::min_max_step_s, B::max_max_step_s, "integrator.max_step", " s");
}

// An upper bound on |p_WF| over every configuration: the joint offsets from the base to the frame and the travel of
// the prismatic joints on the way.
double reach_bound_m(const Model& model, int frame) {
  const Frame& f = model.frames[frame];
  double reach_m = f.X_BF.translation().norm();
  for (int b = f.body; b >= 0; b = model.bodies[b].parent) {
    const Body& body = model.bodies[b];
    reach_m += body.X_PJ.translation().norm();
    if (body.kind == JointKind::prismatic) reach_m += std::max(std::abs(body.lower), std::abs(body.upper));
  }
  return reach_m;
}

void check_contact_law(const ImpactParams& plate) {
  switch (plate.law) {
    case ContactLaw::linear:
      check_positive_up_to(plate.stiffness_N_m, B::max_plate_stiffness_N_m, "impacts.K", " N/m");
      check_within(plate.damping_Ns_m, 0.0, B::max_plate_damping_Ns_m, "impacts.d", " N s/m");
      return;
    case ContactLaw::hunt_crossley: {
      const HuntCrossleyParams& hc = plate.hunt_crossley;
      check_positive_up_to(hc.stiffness_N_mn, B::max_hunt_crossley_stiffness_N_mn, "impacts.K", " N/m^n");
      check_within(hc.damping_Ns_mn1, 0.0, B::max_hunt_crossley_damping_Ns_mn1, "impacts.lambda", " N s/m^(n+1)");
      check_within(hc.exponent, 1.0, B::max_hunt_crossley_exponent, "impacts.n", "");
      return;
    }
  }
}

void check_plate(const Robot& robot, const ImpactParams& plate) {
  if (robot.tcp_frame < 0) throw InputError("impacts", "the model has no TCP frame for the plate to touch");
  const double reach_m = reach_bound_m(robot.rigid, robot.tcp_frame);
  const double farthest_m = reach_m + B::plate_reach_margin_m;
  const std::string field = plate.oriented ? "impacts.point" : "impacts.z";
  if (plate.oriented) {
    if (!plate.plane.point_W.allFinite()) throw InputError("impacts.point", "must be finite");
    if (!plate.plane.normal_W.allFinite()) throw InputError("impacts.normal", "must be finite");
    if (!(plate.plane.normal_W.stableNorm() > 0.0)) throw InputError("impacts.normal", "must not be zero");
  } else if (std::isnan(plate.plate_height_m)) {
    throw InputError("impacts.z", "missing: give the plate's height z [m], or point and normal");
  } else if (!std::isfinite(plate.plate_height_m)) {
    throw InputError("impacts.z", "must be finite");
  }
  const PlatePlane plane = plate_plane(plate);
  const double base_distance_m = std::abs(plane.normal_W.dot(plane.point_W));
  if (base_distance_m > farthest_m)
    throw InputError(field, "a plate " + number_text(base_distance_m) +
                                " m from the base is beyond the arm's reach: the TCP stays within " +
                                number_text(reach_m) + " m of the base, so the plate must come within " +
                                number_text(farthest_m) + " m of it");
  check_contact_law(plate);
}

// Energy Pumping's strike learning: a plate to strike, a TCP, a finite target within the TCP's reach and a gain within
// 0 .. 2 (above 2 each correction overshoots the miss by more than it was: the learning diverges).
void check_strike_learning(const Robot& robot, const SimulationRequest& request) {
  const auto* pumping = std::get_if<EnergyPumpingParams>(&request.controller.params);
  if (!pumping || !pumping->strike) return;
  const StrikeLearningParams& strike = *pumping->strike;
  if (!request.impacts) throw InputError("controller.strike", "needs impacts: the plate the palm strikes");
  if (robot.tcp_frame < 0) throw InputError("controller.strike", "needs a model with a TCP (the palm)");
  if (!strike.target_W.allFinite()) throw InputError("controller.strike.target", "must be finite");
  const double reach_m = reach_bound_m(robot.rigid, robot.tcp_frame);
  if (strike.target_W.norm() > reach_m)
    throw InputError("controller.strike.target", "is " + number_text(strike.target_W.norm()) +
                                                     " m from the base, beyond the TCP's reach of " +
                                                     number_text(reach_m) + " m");
  check_within(strike.gain, 0.0, 2.0, "controller.strike.gain", "");
}

}  // namespace

void check_simulation_request(const Robot& robot, const SimulationRequest& request) {
  const int n = robot.dof();
  check_timing(request.duration_s, request.sample_rate_Hz);
  checked_equilibrium(robot, request.setup);
  for (const NamedModeTarget& named : named_mode_targets(robot, request))
    check_within(named.target.energy_J, B::min_energy_J, B::max_energy_J, named.energy_field, " J");
  check_controller(request.controller, n);
  if (request.startup) check_startup(*request.startup, request.controller);
  check_joint_values(request.friction.motor_Nms_rad, n, B::max_damping_gain_Nms_rad, "friction.motor", " N m s/rad");
  check_joint_values(request.friction.link_Nms_rad, n, B::max_damping_gain_Nms_rad, "friction.link", " N m s/rad");
  check_torque_limits(request.torque_limit_Nm, n);
  if (request.impacts) check_plate(robot, *request.impacts);
  check_strike_learning(robot, request);
  check_metric_windows(request.metric_windows);
  check_integrator(request.integrator);
  check_step_budget(request.duration_s, request.integrator);
}

void check_comparison_request(const Robot& robot, const ComparisonRequest& request) {
  check_timing(request.duration_s, request.sample_rate_Hz);
  checked_equilibrium(robot, request.setup);
  if (request.target.generator < 1 || request.target.generator > robot.dof())
    throw InputError("generator", "mode " + std::to_string(request.target.generator) +
                                      " does not exist: the model has modes 1.." + std::to_string(robot.dof()));
  check_within(request.target.energy_J, B::min_energy_J, B::max_energy_J, "energy", " J");
  check_metric_windows(request.metric_windows);
  check_reference_step(request.esp_reference_step_s, "esp_reference_step");
}

}  // namespace nnm
