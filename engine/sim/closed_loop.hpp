#pragma once
// The arm with motors, friction, plate and a schedule of controllers as one ODE x' = f(t, x) for the BDF: its exact
// Jacobian by forward-mode AD, the signals of a frame, and the root functions of every discontinuity and event.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "engine/control/control_context.hpp"
#include "engine/control/energy_pumping.hpp"
#include "engine/control/esp_damping_regulation.hpp"
#include "engine/control/esp_tracking.hpp"
#include "engine/control/free_release.hpp"
#include "engine/control/link_jets.hpp"
#include "engine/control/link_damping_regulation.hpp"
#include "engine/control/non_modal.hpp"
#include "engine/control/pd_hold.hpp"
#include "engine/control/startup.hpp"
#include "engine/dynamics/autodiff.hpp"
#include "engine/plant/elastic_arm.hpp"
#include "engine/sim/plate_contact.hpp"
#include "engine/sim/simulate.hpp"

namespace nnm {

using Controller = std::variant<FreeRelease, LinkDampingRegulation, PdHold, Startup, EnergyPumping, EspTracking,
                                NonModal, EspDampingRegulation>;

// A controller and the time it takes over; its clock (ControlContext::t_s) starts there.
struct ControllerPhase {
  Controller controller;
  double start_s = 0.0;
  std::string name;
};

// Drives, friction and plate of the full plant (physics.md eqs. 1-2 and 4).
struct PlantParameters {
  Eigen::VectorXd motor_inertia_kgm2;
  Eigen::VectorXd motor_friction_Nms_rad;            // D_m
  Eigen::VectorXd link_friction_Nms_rad;             // D_l, unless a controller sets the link damping
  std::optional<ImpactParams> plate;                 // its plane's normal of unit length
  double potential_at_equilibrium_J = 0.0;           // V_eq of (3)
  Eigen::VectorXd torque_limit_Nm;                   // |u_i| bound of driven motors; infinite = none
};

// x = (q, q', theta, theta', w, w_c): w is the supplied energy, the integral of psi^T theta' - q'^T D_l q' + q'^T tau_ext,
// integrated alongside so that E(t) - E(0) = w(t) checks the whole loop (physics.md 1, eq. 3); w_c is the plate's part
// of it, the integral of q'^T J_v^T n F = F n^T p', so that a contact's dissipation is exact, not read from frames.
struct StateLayout {
  int n = 0;
  int size() const { return 4 * n + 2; }
  int q() const { return 0; }
  int qd() const { return n; }
  int theta() const { return 2 * n; }
  int thetad() const { return 3 * n; }
  int supplied() const { return 4 * n; }
  int contact_work() const { return 4 * n + 1; }
};

// What a root function watches; index = the joint (limits, bounds) or the phase it starts.
enum class RootKind {
  phase_switch, plate_surface, plate_push, joint_lower, joint_upper, deflection_lower, deflection_upper, rest_point,
  torque_upper, torque_lower
};

// Whether a motor's input sits at its torque limit: a discrete state switched at the roots of L - u and u + L, so that
// f stays smooth between them (the demand u is what the controller asks for).
enum class Saturation { none, upper, lower };
struct RootSpec {
  RootKind kind = RootKind::phase_switch;
  int index = -1;
};

// All intermediate quantities of one evaluation of f.
template <class S>
struct LoopWorkspace {
  explicit LoopWorkspace(const ElasticArm& arm);
  ElasticArmDataTpl<S> arm_data;
  ElasticArmDataTpl<S> energy_data;
  ControlContext<S> context;
  PlateContact<S> contact;
  Eigen::VectorX<S> tau_ext_Nm;          // contact torque plus a controller's link damping torque -d q'
  Eigen::VectorX<S> u_demand_Nm;         // the controller's input before the torque limits
  Eigen::VectorX<S> u_Nm, thetadd;       // the input applied
  S link_damping_Nms_rad = S(0);         // d of controllers 1 and 2
  bool damping_override = false;
  bool kinematics_done = false;          // arm_data.dynamics holds the kinematics at q (I_W only after ABA)
  S power_W = S(0);
  S contact_power_W = S(0);              // the plate's share of power_W
};

class ClosedLoop {
 public:
  // modal_direction: Dq of the mode whose rest points (zero crossings of Dq^T q') are roots; empty for none.
  ClosedLoop(const ElasticArm& arm, PlantParameters plant, std::vector<ControllerPhase> phases,
             Eigen::VectorXd modal_direction, double energy_target_J);

  const StateLayout& layout() const { return layout_; }
  const ElasticArm& arm() const { return arm_; }

  void rhs(double t, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> xdot);
  void jacobian(double t, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::MatrixXd> dfdx);
  // Every signal of a frame at (t, x), written into f (whose vectors keep their storage when already sized).
  void frame(double t, const Eigen::Ref<const Eigen::VectorXd>& x, SimulationFrame& f);
  // The part of a frame read off the state, without an evaluation: t, q, q', theta, theta', the supplied energy, E_d.
  void frame_state(double t, const Eigen::Ref<const Eigen::VectorXd>& x, SimulationFrame& f) const;
  SimulationFrame frame(double t, const Eigen::Ref<const Eigen::VectorXd>& x) {
    SimulationFrame f;
    frame(t, x, f);
    return f;
  }
  // E of (3) at x.
  double energy(const Eigen::Ref<const Eigen::VectorXd>& x);
  // The plate's force along its normal at x under the current contact state (0 out of contact or without a plate).
  double contact_force_N(const Eigen::Ref<const Eigen::VectorXd>& x);

  const std::vector<RootSpec>& roots() const { return roots_; }
  void root_values(double t, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> g);

  // Discrete state: the active phase and the plate contact (below the plate and pushing).
  int phase() const { return phase_; }
  int phase_count() const { return static_cast<int>(phases_.size()); }
  const ControllerPhase& phase_at(int index) const { return phases_[index]; }
  void enter_phase(int index) { phase_ = index; }
  bool contact_active() const { return below_plate_ && plate_pushing_; }
  // Sets the plate flags from the values at x (away from a root).
  void init_plate_flags(const Eigen::Ref<const Eigen::VectorXd>& x);
  void set_plate_flags(bool below, bool pushing) { below_plate_ = below; plate_pushing_ = pushing; }
  bool below_plate() const { return below_plate_; }
  bool plate_pushing() const { return plate_pushing_; }
  bool motors_locked() const;
  Saturation saturation(int joint) const { return saturation_[joint]; }
  void set_saturation(int joint, Saturation state) { saturation_[joint] = state; }
  // The state each joint's demand at (t, x) calls for under the current phase and contact (none for locked motors
  // and unlimited joints).
  std::vector<Saturation> saturation_at(double t, const Eigen::Ref<const Eigen::VectorXd>& x);
  double torque_limit_Nm(int joint) const { return plant_.torque_limit_Nm(joint); }

  long rhs_evaluations() const { return rhs_evaluations_; }
  long jacobian_evaluations() const { return jacobian_evaluations_; }

 private:
  // The plate at x (distance, push and, in contact, force), computed once per state (plate_state_).
  const PlateContact<double>& plate_contact_at(const Eigen::Ref<const Eigen::VectorXd>& x);
  // Everything at (t, x); without link_acceleration, q'' is left out unless the controller needs it (frames).
  template <class S>
  void evaluate(double t, const Eigen::VectorX<S>& x, LoopWorkspace<S>& ws, bool link_acceleration = true);
  // q''' = d/dt q''(q, q', theta) at the values of ws (time jets through RNEA; a controller's link damping d
  // counts as constant over the instant: no law that needs q''' sets it).
  const Eigen::VectorXd& link_jerk(LoopWorkspace<double>& ws);

  const ElasticArm& arm_;
  PlantParameters plant_;
  std::vector<ControllerPhase> phases_;
  Eigen::VectorXd modal_direction_;
  double energy_target_J_;
  StateLayout layout_;
  std::vector<RootSpec> roots_;
  int phase_ = 0;
  bool below_plate_ = false, plate_pushing_ = false;
  std::vector<Saturation> saturation_;
  LoopWorkspace<double> ws_;
  LoopWorkspace<AdScalar> ws_ad_;
  Eigen::VectorXd x_values_;
  AdVector x_ad_;
  LinkJets link_jets_;                  // the link jerk's stage, shared with the controller's passes
  ForwardDynamicsDerivativesData aba_derivatives_;  // the Jacobian's q'' by the analytical derivatives of ABA
  Eigen::VectorXd jerk_tau_Nm_;         // tau + r of the jerk's ABA pass
  PlateContact<TimeJet2> jerk_contact_;
  Eigen::VectorX<TimeJet2> jerk_q_, jerk_v_, jerk_a_;
  Eigen::VectorXd jerk_;
  const Eigen::VectorXd no_friction_;   // empty: the link damping comes with tau_ext
  // The plate at the last state the roots or the contact force asked about: at a step's end both ask for the same.
  PlateContact<double> plate_state_;
  Eigen::VectorXd plate_state_x_;
  bool plate_state_active_ = false;
  long rhs_evaluations_ = 0, jacobian_evaluations_ = 0;
};

}  // namespace nnm
