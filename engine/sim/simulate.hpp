#pragma once
// One simulation of the elastic-joint arm (physics.md 1, 3, 4, 5): the request, the streaming callbacks, the result.
// Plain structs; JSON lives in server/api/simulation_json.
#include <Eigen/Core>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "engine/common/warnings.hpp"
#include "engine/control/esp_gains.hpp"
#include "engine/control/strike_learning.hpp"
#include "engine/metrics/simulation_record.hpp"
#include "engine/model/robot.hpp"
#include "engine/model/setup_request.hpp"

namespace nnm {

// A periodic orbit of the conservative arm: mode `generator` (1-based, ascending linear frequency) whose rest point
// q+ (sub-generator k.1) has energy `energy_J` (physics.md 2).
struct ModeTarget {
  int generator = 1;
  double energy_J = 0.0;
};

// Where the arm starts, always at rest with the motors at theta_0: at the equilibrium q_eq, or at q+ of a mode.
struct InitialState {
  enum class Kind { equilibrium, on_generator };
  Kind kind = Kind::equilibrium;
  ModeTarget mode;                                    // Kind::on_generator
};

// How the motors are held while a link-side damping law acts (controllers 1 and 2): locked exactly at theta_0
// (the conservative system of the modes, theta' = 0) or by the motor PD (3) with theta_d = theta_0.
enum class MotorHoldKind { locked, pd };

// 1. Free release with link-side damping D_l = d I (study 3.3): d > 0 dissipates, d < 0 injects energy.
struct FreeReleaseParams {
  static constexpr const char* kType = "free";
  static constexpr bool kNeedsTarget = false;  // whether it needs controller.target (checked before the run)
  double link_damping_Nms_rad = 0.0;
  MotorHoldKind motor_hold = MotorHoldKind::locked;
};

// 2. Link-side damping energy regulation D_l = d I, d = K_E tanh(2 (E - E_d)) (study 4.1.1). A simulation-only
// device: no real actuator can set the link damping.
struct LinkDampingRegulationParams {
  static constexpr const char* kType = "link_damping_regulation";
  static constexpr bool kNeedsTarget = true;
  double gain_K_E_Nms_rad = 0.2;
  MotorHoldKind motor_hold = MotorHoldKind::locked;
};

// 3. Motor PD hold u = Kp (theta_d - theta) - Kd theta' + psi(theta_d - q_s), q_s the static link position for theta_d
// (ControllerSpec::hold_theta_d_rad, default theta_0).
struct PdHoldParams {
  static constexpr const char* kType = "pd_hold";
  static constexpr bool kNeedsTarget = false;
};

// Iterative learning of the strike point (engine/control/strike_learning.hpp): with impacts, the palm's hits are driven
// towards target_W (projected onto the plate) by a per-hit motor-side offset of Energy Pumping's theta_0; gain 0 only
// records the hits.
struct StrikeLearningParams {
  Eigen::Vector3d target_W = Eigen::Vector3d::Zero();
  double gain = 0.15;                                 // measured on the David-like arm (README, docs/study.md)
};

// 5. Energy Pumping (study 4.1.2): theta_d = theta_0 - eps tanh(2 (E - E_d)) tanh(Dq^T q' / v_s) Dq, by the PD (3).
struct EnergyPumpingParams {
  static constexpr const char* kType = "energy_pumping";
  static constexpr bool kNeedsTarget = true;
  // Motor offset per unit Dq = (q+ - q-)/2 at full energy error. Unset: 0.2 from E_d = 1 J up, 0.2 J / E_d below.
  // The pumped power goes as eps tanh(2 (E - E_d)) E against a loss that goes as E, so a fixed eps leaves the same
  // gap in joules at every energy, a large one relative to a small E_d; a large eps at high energy makes the band swing.
  std::optional<double> eps;
  // v_s [rad^2/s]. Unset: the target orbit's peak of Dq^T q', which scales with the energy (a fixed v_s pumps weakly
  // at low energy, where s(t) never leaves its linear range, and bang-bangs at high energy).
  std::optional<double> velocity_scale_rad2_s;
  std::optional<StrikeLearningParams> strike;         // learning of the strike point (needs impacts)
};

// ESP tracking's reference: the mode's seamless Fourier series, or the study's seamed one (one simulated period,
// finite-difference derivatives, repeated; engine/control/seamed_reference.hpp).
enum class EspReferenceKind { fourier, seamed };

// 6. ESP tracking of the target mode's periodic reference, starting at its rest point q+ at t = 0.
struct EspTrackingParams {
  static constexpr const char* kType = "esp_tracking";
  static constexpr bool kNeedsTarget = true;
  EspGains gains;
  EspReferenceKind reference = EspReferenceKind::fourier;
  double reference_step_s = 1e-3;                     // h of the seamed reference (a 1 kHz control loop's samples)
};

inline const char* esp_reference_name(EspReferenceKind kind) {
  switch (kind) {
    case EspReferenceKind::fourier: return "fourier";
    case EspReferenceKind::seamed: return "seamed";
  }
  return "unknown";
}

// 7. Non-modal baseline: per joint a sinusoid between the mode's turning points with its period, rigid inverse dynamics
// through psi^-1 as motor feed-forward, tracked by the motor PD.
struct NonModalParams {
  static constexpr const char* kType = "non_modal";
  static constexpr bool kNeedsTarget = true;
};

// 8. ESP with energy-regulating damping (the study's 5.2): ESP regulation at q_eq whose link damping D follows
// D = K_E tanh(2 (E - E_d)); gains.link_damping_Nms_rad is unused (D is set online).
struct EspDampingRegulationParams {
  static constexpr const char* kType = "esp_damping_regulation";
  static constexpr bool kNeedsTarget = true;
  double gain_K_E_Nms_rad = 20.0;
  EspGains gains;
};

// Every alternative holds plain numbers only (per-joint values live in ControllerSpec), so that requests copy and
// reassign without allocation. Each names its scenario "type" (kType) and whether it needs a target; the API reads and writes, and the simulation
// builds, each alternative by an overload of its own, so that a new one fails to compile until all three exist.
using ControllerParams = std::variant<FreeReleaseParams, LinkDampingRegulationParams, PdHoldParams,
                                      EnergyPumpingParams, EspTrackingParams, NonModalParams,
                                      EspDampingRegulationParams>;

struct ControllerSpec {
  ControllerParams params;
  std::optional<ModeTarget> target;                   // required by 2, 5, 6, 7, 8; for 1 and 3 it only feeds the metrics
  // The motor PD of controllers 3, 5, 7 and of every hold (also after a start-up), one per joint; empty = the model
  // file's motor_pd.
  std::vector<double> motor_kp_Nm_rad;
  std::vector<double> motor_kd_Nms_rad;
  std::vector<double> hold_theta_d_rad;               // controller 3's set point, one per joint; empty = theta_0
};

// 4. Start-up on a mode (study 4.1.1, Fig. 4.2): from rest at the equilibrium, ESP regulation moves the link to q+ of
// a target (the controller's unless given) on a C^4 ramp; at switch_time_s the motors return to theta_0 by the
// controller's motor PD and the controller takes over.
struct StartupParams {
  std::optional<ModeTarget> target;                   // the start point's orbit; nullopt = the controller's target
  double ramp_time_s = 1.0;
  double switch_time_s = 2.0;
  EspGains gains;
};

// Hunt-Crossley contact (Hunt & Crossley 1975; Marhefka & Orin 1999): F = k delta^n + lambda delta^n delta' for a
// penetration delta > 0; nonlinear and dissipative, zero at the surface at any speed.
struct HuntCrossleyParams {
  double stiffness_N_mn = 6.0e4;                      // k [N/m^n]: 6000 N/m times (1 cm)^(1 - n), the linear plate's at 1 cm
  double damping_Ns_mn1 = 4.5e4;                      // lambda [N s/m^(n+1)]: restitution e = 0.66 at 1 m/s
  double exponent = 1.5;                              // n (Hertz: 3/2), >= 1
};

// The plate's plane: through point_W with the normal normal_W (base frame; towards the free side, any length > 0).
struct PlatePlane {
  Eigen::Vector3d point_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitZ();
};

// How the plate pushes: the linear spring-damper of physics.md 4 or Hunt-Crossley.
enum class ContactLaw { linear, hunt_crossley };

// ImpactParams::plate_height_m of a scenario without impacts.z: refused by check_simulation_request unless a plate
// sweep sets each run's height.
inline constexpr double kPlateHeightNotGiven = std::numeric_limits<double>::quiet_NaN();

// A plate (physics.md 4): horizontal at z = plate_height_m in the base frame unless oriented in `plane`. The TCP's
// penetration delta = -n^T (p - p0) and its rate delta' give the push along n: linear K delta + d delta', or
// Hunt-Crossley; F = max(0, push) while delta > 0. (Plain members rather than nested optionals: GCC 12 warns
// maybe-uninitialized on an optional inside the request's optional.)
struct ImpactParams {
  ImpactParams() = default;
  // The linear horizontal plate of physics.md 4.
  ImpactParams(double plate_height, double stiffness, double damping)
      : plate_height_m(plate_height), stiffness_N_m(stiffness), damping_Ns_m(damping) {}

  double plate_height_m = -0.375;
  double stiffness_N_m = 6000.0;                      // linear K
  double damping_Ns_m = 2000.0;                       // linear d
  ContactLaw law = ContactLaw::linear;
  HuntCrossleyParams hunt_crossley;                   // the law's parameters when law is hunt_crossley
  bool oriented = false;                              // the plate lies in `plane`, not at plate_height_m
  PlatePlane plane;
};

// The plane of a plate: its own, or the horizontal one through (0, 0, z*); the normal of unit length.
PlatePlane plate_plane(const ImpactParams& plate);

// Overrides of the model file's viscous friction; empty = the model's.
struct FrictionOverride {
  Eigen::VectorXd motor_Nms_rad;                      // D_m
  Eigen::VectorXd link_Nms_rad;                       // D_l
};

// The BDF's tolerances (every state component: rad, rad/s, J) and step bound. The defaults keep the energy balance
// to 2.5e-5 J over 10 s of Energy Pumping on the David-like arm (1e-8 / 1e-10: 2.4e-7 J, at 2.5 times the steps).
struct IntegratorSettings {
  double relative_tolerance = 1e-6;
  double absolute_tolerance = 1e-7;
  double max_step_s = 0.01;
};

struct SimulationRequest {
  SetupRequest setup;                                 // sigma and the equilibrium (q_eq or theta_0)
  InitialState initial;
  ControllerSpec controller;
  std::optional<StartupParams> startup;
  FrictionOverride friction;
  std::optional<ImpactParams> impacts;
  // |u_i| <= torque_limit_Nm(i) on every motor the controller drives (locked motors are an idealisation without a
  // limit); empty = the model file's motor_torque_limit, infinite (unlimited) where the model gives none.
  Eigen::VectorXd torque_limit_Nm;
  double duration_s = 10.0;
  double sample_rate_Hz = 1000.0;                     // frames in the result
  MetricWindows metric_windows;
  IntegratorSettings integrator;
};

enum class SimulationEventKind {
  contact_begin, contact_end, controller_switch, joint_limit_reached, joint_limit_left, deflection_bound,
  saturation_begin, saturation_end                    // a motor's input reaches (leaves) its torque limit
};

struct SimulationEvent {
  double t_s = 0.0;
  SimulationEventKind kind = SimulationEventKind::contact_begin;
  int joint = -1;                                     // for limit, bound and saturation events
  std::string message;
};

enum class SimulationStopReason {
  completed,
  cancelled,
  deflection_bound,                                   // an elastic element reached its bound: a hard stop, not an overshoot
  integrator_failure
};

// The resolved set-up: equilibrium, motors and the target orbit, for displays and checks.
struct SimulationSetup {
  Eigen::VectorXd q_eq_rad, theta_0_rad;
  bool has_target = false;
  ModeTarget target;
  double target_period_s = 0.0;
  Eigen::VectorXd q_plus_rad, q_minus_rad;            // target orbit's rest points
};

// One contact with the plate, from its contact_begin to its contact_end (or the run's end): the energy the plate took
// from the arm, -integral of F n^T p' (exact: a quadrature of the integrator, closed_loop.hpp), and the largest force
// over the integrator's steps within it.
struct ContactRecord {
  double begin_s = 0.0, end_s = 0.0;
  bool ended = false;                                 // false: the run ended in contact
  double dissipated_J = 0.0;
  double peak_force_N = 0.0;
};

struct SolverStatistics {
  long steps = 0;
  long rhs_evaluations = 0;
  long jacobian_evaluations = 0;
  long root_events = 0;
};

struct SimulationResult {
  SimulationSetup setup;
  std::vector<SimulationFrame> frames;                // at sample_rate_Hz, t = 0 .. end
  std::vector<SimulationEvent> events;
  std::vector<PalmMark> palm_marks;
  std::vector<ContactRecord> contacts;                // every contact with the plate, in time order
  std::vector<StrikeCycle> strike_cycles;             // every hit of a run with strike learning (empty otherwise)
  SimulationMetrics metrics;
  SimulationStopReason stop_reason = SimulationStopReason::completed;
  std::string stop_message;
  double end_time_s = 0.0;
  double wall_time_s = 0.0;                           // the whole call, modes included
  double integration_time_s = 0.0;                    // the integrator loop alone
  double realtime_factor = 0.0;                       // end_time_s / integration_time_s
  SolverStatistics solver;
  std::vector<InputWarning> warnings;                 // metric windows past end_time_s (metric_window_warnings)
};

// Streaming and cancellation. Every member may be empty.
struct SimulationCallbacks {
  std::function<void(const SimulationFrame&)> on_frame;          // at frame_rate_Hz of simulated time
  double frame_rate_Hz = 60.0;
  std::function<void(double fraction, const std::string& message)> on_progress;
  std::function<bool()> cancelled;                                // polled between steps
};

// Runs one scenario. Throws InputError naming the request field (as the scenario JSON path, e.g. "initial.energy",
// "controller.target") for a request the model cannot serve: sizes, sigma range, an energy beyond the generator's reach.
SimulationResult simulate(const Robot& robot, const SimulationRequest& request, const SimulationCallbacks& callbacks);

const char* stop_reason_name(SimulationStopReason reason);
const char* event_kind_name(SimulationEventKind kind);
const char* controller_type_name(const ControllerParams& params);   // the scenario's "type" names

}  // namespace nnm
