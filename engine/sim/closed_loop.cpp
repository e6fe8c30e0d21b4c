#include "engine/sim/closed_loop.hpp"

#include <cmath>
#include <limits>

#include "engine/control/time_jet.hpp"
#include "engine/dynamics/aba.hpp"
#include "engine/dynamics/energy.hpp"
#include "engine/dynamics/kinematics.hpp"

namespace nnm {
namespace {

constexpr double kUnlimited = std::numeric_limits<double>::infinity();

}  // namespace

template <class S>
LoopWorkspace<S>::LoopWorkspace(const ElasticArm& arm)
    : arm_data(arm),
      energy_data(arm),
      context(arm.dof()),
      tau_ext_Nm(Eigen::VectorX<S>::Zero(arm.dof())),
      u_demand_Nm(Eigen::VectorX<S>::Zero(arm.dof())),
      u_Nm(Eigen::VectorX<S>::Zero(arm.dof())),
      thetadd(Eigen::VectorX<S>::Zero(arm.dof())) {
  contact.tau_ext_Nm = Eigen::VectorX<S>::Zero(arm.dof());
}

ClosedLoop::ClosedLoop(const ElasticArm& arm, PlantParameters plant, std::vector<ControllerPhase> phases,
                       Eigen::VectorXd modal_direction, double energy_target_J)
    : arm_(arm),
      plant_(std::move(plant)),
      phases_(std::move(phases)),
      modal_direction_(std::move(modal_direction)),
      energy_target_J_(energy_target_J),
      layout_{arm.dof()},
      ws_(arm),
      ws_ad_(arm),
      x_values_(layout_.size()),
      link_jets_(arm.model()),
      aba_derivatives_(arm.model()),
      jerk_tau_Nm_(arm.dof()),
      jerk_q_(arm.dof()),
      jerk_v_(arm.dof()),
      jerk_a_(arm.dof()),
      jerk_(Eigen::VectorXd::Zero(arm.dof())) {
  const int n = arm.dof();
  if (plant_.torque_limit_Nm.size() == 0) plant_.torque_limit_Nm = Eigen::VectorXd::Constant(n, kUnlimited);
  saturation_.assign(n, Saturation::none);
  for (int k = 1; k < phase_count(); ++k) roots_.push_back({RootKind::phase_switch, k});
  if (plant_.plate) {
    roots_.push_back({RootKind::plate_surface, -1});
    roots_.push_back({RootKind::plate_push, -1});
  }
  for (int i = 0; i < n; ++i) {
    const Body& body = arm.model().bodies[i];
    if (std::isfinite(body.lower) && body.lower < body.upper) {
      roots_.push_back({RootKind::joint_lower, i});
      roots_.push_back({RootKind::joint_upper, i});
    }
    if (std::isfinite(arm.deflection_bounds[i].lower_rad)) roots_.push_back({RootKind::deflection_lower, i});
    if (std::isfinite(arm.deflection_bounds[i].upper_rad)) roots_.push_back({RootKind::deflection_upper, i});
  }
  if (modal_direction_.size() == n) roots_.push_back({RootKind::rest_point, -1});
  for (int i = 0; i < n; ++i)
    if (std::isfinite(plant_.torque_limit_Nm(i))) {
      roots_.push_back({RootKind::torque_upper, i});
      roots_.push_back({RootKind::torque_lower, i});
    }
}

bool ClosedLoop::motors_locked() const {
  return std::visit([](const auto& controller) { return controller.motors_locked(); }, phases_[phase_].controller);
}

template <class S>
void ClosedLoop::evaluate(double t, const Eigen::VectorX<S>& x, LoopWorkspace<S>& ws, bool link_acceleration) {
  const int n = layout_.n;
  ControlContext<S>& c = ws.context;
  ControllerPhase& phase = phases_[phase_];
  c.t_s = t - phase.start_s;
  c.q = x.segment(layout_.q(), n);
  c.qd = x.segment(layout_.qd(), n);
  c.theta = x.segment(layout_.theta(), n);
  c.thetad = x.segment(layout_.thetad(), n);
  const Model& model = arm_.model();
  std::visit(
      [&](auto& controller) {
        // One kinematics for the contact, the energy and ABA; the body inertias I_W only for ABA in doubles (AD
        // scalars take q'' from the analytical derivatives of ABA).
        constexpr bool by_derivatives = std::is_same_v<S, AdScalar>;
        const bool aba = link_acceleration || controller.needs_link_jerk();
        ws.kinematics_done = aba || controller.needs_energy() || plant_.plate.has_value();
        if (aba && !by_derivatives) position_stage<S>(model, ws.arm_data.dynamics, c.q);
        else if (ws.kinematics_done) forward_kinematics<S>(model, ws.arm_data.dynamics, c.q);
        if (plant_.plate)
          plate_contact_after_kinematics<S>(model, ws.arm_data.dynamics, arm_.robot.tcp_frame, *plant_.plate, c.qd,
                                            contact_active(), ws.contact);
        if (controller.needs_energy())
          c.energy_J = link_energy_after_kinematics<S>(arm_, ws.arm_data, c.q, c.qd, c.theta) -
                       plant_.potential_at_equilibrium_J;
        const std::optional<S> damping = controller.template link_damping<S>(c);
        ws.damping_override = damping.has_value();
        ws.tau_ext_Nm = ws.contact.tau_ext_Nm;
        if (damping) {
          ws.link_damping_Nms_rad = *damping;
          ws.tau_ext_Nm -= *damping * c.qd;
        }
        const Eigen::VectorXd& friction = damping ? no_friction_ : plant_.link_friction_Nms_rad;
        if (aba) {
          if constexpr (by_derivatives)
            c.qdd = link_acceleration_by_derivatives(arm_, ws.arm_data, aba_derivatives_, c.q, c.qd, c.theta, friction,
                                                     ws.tau_ext_Nm);
          else
            c.qdd = link_acceleration_at_position_stage<S>(arm_, ws.arm_data, c.q, c.qd, c.theta, friction,
                                                           ws.tau_ext_Nm);
          c.psi_Nm = ws.arm_data.psi;
        } else {
          c.psi_Nm = elastic_torques<S>(arm_, ws.arm_data, c.q, c.theta);
        }
        if (controller.needs_link_jerk()) {
          c.link_jets = &link_jets_;
          if constexpr (std::is_same_v<S, double>) c.qddd = link_jerk(ws);
          else c.qddd = ws_.context.qddd;  // jacobian() evaluated the values first
        }
        ws.u_demand_Nm = controller.template motor_input<S>(c);
      },
      phase.controller);
  ws.u_Nm = ws.u_demand_Nm;
  for (int i = 0; i < n; ++i) {
    switch (saturation_[i]) {
      case Saturation::none: break;
      case Saturation::upper: ws.u_Nm(i) = S(plant_.torque_limit_Nm(i)); break;
      case Saturation::lower: ws.u_Nm(i) = S(-plant_.torque_limit_Nm(i)); break;
    }
  }
  // Motor side, eq. (2); locked motors stay at theta_0 and u is the torque that holds them.
  if (motors_locked()) {
    ws.thetadd.setZero();
  } else {
    for (int i = 0; i < n; ++i)
      ws.thetadd(i) = (ws.u_Nm(i) - plant_.motor_friction_Nms_rad(i) * c.thetad(i) - c.psi_Nm(i)) /
                      plant_.motor_inertia_kgm2(i);
  }
  // The power the link side receives, written from the physics rather than from the torque ABA was given.
  ws.contact_power_W = c.qd.dot(ws.contact.tau_ext_Nm);
  S power = c.psi_Nm.dot(c.thetad) + ws.contact_power_W;
  if (ws.damping_override) power -= ws.link_damping_Nms_rad * c.qd.squaredNorm();
  else power -= c.qd.dot(plant_.link_friction_Nms_rad.cast<S>().cwiseProduct(c.qd));
  ws.power_W = power;
}

const Eigen::VectorXd& ClosedLoop::link_jerk(LoopWorkspace<double>& ws) {
  // Along the motion rnea(q, q', q'') = tau(q, q', theta); differentiating once, M q''' = tau' - R with
  // R = d/dt rnea(q, q', a) at fixed a = q'', which RNEA in time jets gives as the first derivative of
  // rnea(q + q' t, q' + q'' t, q''). tau' = psi'(phi) (theta' - q') - D_l q'' + tau_ext'. The stage's jets of q carry
  // q'' too (the first derivatives do not see it) for the controller's passes at the same stage.
  const int n = layout_.n;
  const ControlContext<double>& c = ws.context;
  const Model& model = arm_.model();
  for (int i = 0; i < n; ++i) {
    jerk_q_(i) = time_jet(c.q(i), c.qd(i), c.qdd(i));
    jerk_v_(i) = time_jet(c.qd(i), c.qdd(i), 0.0);
    jerk_a_(i) = time_jet(c.qdd(i), 0.0, 0.0);
  }
  link_jets_.set_position(jerk_q_);
  const Eigen::VectorX<TimeJet2>& rnea_jet = link_jets_.rnea(jerk_v_, jerk_a_);
  const Eigen::VectorXd stiffness = elastic_stiffnesses(arm_, c.theta - c.q);
  for (int i = 0; i < n; ++i) {
    const double friction = ws.damping_override ? ws.link_damping_Nms_rad : plant_.link_friction_Nms_rad(i);
    jerk_(i) = stiffness(i) * (c.thetad(i) - c.qd(i)) - friction * c.qdd(i) - jet_d1(rnea_jet(i));
  }
  if (plant_.plate && contact_active()) {
    plate_contact_after_kinematics<TimeJet2>(model, link_jets_.data(), arm_.robot.tcp_frame, *plant_.plate, jerk_v_,
                                             true, jerk_contact_);
    for (int i = 0; i < n; ++i) jerk_(i) += jet_d1(jerk_contact_.tau_ext_Nm(i));
  }
  // M^-1 by ABA at the evaluation's stage, linear in tau: aba(q', tau + r) - aba(q', tau) = M^-1 r, aba(q', tau) = q''.
  jerk_tau_Nm_ = ws.arm_data.tau + jerk_;
  jerk_ = aba_at_position_stage<double>(model, ws.arm_data.dynamics, c.qd, jerk_tau_Nm_) - c.qdd;
  return jerk_;
}

void ClosedLoop::rhs(double t, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> xdot) {
  ++rhs_evaluations_;
  x_values_ = x;
  evaluate<double>(t, x_values_, ws_);
  const int n = layout_.n;
  xdot.segment(layout_.q(), n) = ws_.context.qd;
  xdot.segment(layout_.qd(), n) = ws_.context.qdd;
  xdot.segment(layout_.theta(), n) = ws_.context.thetad;
  xdot.segment(layout_.thetad(), n) = ws_.thetadd;
  xdot(layout_.supplied()) = ws_.power_W;
  xdot(layout_.contact_work()) = ws_.contact_power_W;
}

void ClosedLoop::jacobian(double t, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::MatrixXd> dfdx) {
  ++jacobian_evaluations_;
  x_values_ = x;
  evaluate<double>(t, x_values_, ws_);
  const int n = layout_.n, size = layout_.size();
  seed_ad_vector(x_values_, size, 0, x_ad_);
  evaluate<AdScalar>(t, x_ad_, ws_ad_);
  const auto put_row = [&](int row, const AdScalar& value) {
    if (value.derivatives().size() == 0) dfdx.row(row).setZero();
    else dfdx.row(row) = value.derivatives().transpose();
  };
  for (int i = 0; i < n; ++i) {
    put_row(layout_.q() + i, ws_ad_.context.qd(i));
    put_row(layout_.qd() + i, ws_ad_.context.qdd(i));
    put_row(layout_.theta() + i, ws_ad_.context.thetad(i));
    put_row(layout_.thetad() + i, ws_ad_.thetadd(i));
  }
  put_row(layout_.supplied(), ws_ad_.power_W);
  put_row(layout_.contact_work(), ws_ad_.contact_power_W);
}

double ClosedLoop::energy(const Eigen::Ref<const Eigen::VectorXd>& x) {
  const int n = layout_.n;
  x_values_ = x;
  return link_energy<double>(arm_, ws_.energy_data, x_values_.segment(layout_.q(), n),
                             x_values_.segment(layout_.qd(), n), x_values_.segment(layout_.theta(), n)) -
         plant_.potential_at_equilibrium_J;
}

double ClosedLoop::contact_force_N(const Eigen::Ref<const Eigen::VectorXd>& x) {
  if (!plant_.plate || !contact_active()) return 0.0;
  return plate_contact_at(x).force_N;
}

const PlateContact<double>& ClosedLoop::plate_contact_at(const Eigen::Ref<const Eigen::VectorXd>& x) {
  if (plate_state_x_.size() == x.size() && plate_state_active_ == contact_active() && plate_state_x_ == x)
    return plate_state_;
  x_values_ = x;
  const int n = layout_.n;
  plate_contact(arm_.model(), ws_.energy_data.dynamics, arm_.robot.tcp_frame, *plant_.plate,
                x_values_.segment(layout_.q(), n), x_values_.segment(layout_.qd(), n), contact_active(),
                plate_state_);
  plate_state_x_ = x;
  plate_state_active_ = contact_active();
  return plate_state_;
}

void ClosedLoop::frame_state(double t, const Eigen::Ref<const Eigen::VectorXd>& x, SimulationFrame& f) const {
  const int n = layout_.n;
  f.t_s = t;
  f.q_rad = x.segment(layout_.q(), n);
  f.qd_rad_s = x.segment(layout_.qd(), n);
  f.theta_rad = x.segment(layout_.theta(), n);
  f.thetad_rad_s = x.segment(layout_.thetad(), n);
  f.supplied_energy_J = x(layout_.supplied());
  f.energy_target_J = energy_target_J_;
}

void ClosedLoop::frame(double t, const Eigen::Ref<const Eigen::VectorXd>& x, SimulationFrame& f) {
  x_values_ = x;
  evaluate<double>(t, x_values_, ws_, false);
  const ControlContext<double>& c = ws_.context;
  frame_state(t, x, f);
  f.u_Nm = ws_.u_Nm;
  const bool has_energy =
      std::visit([](const auto& controller) { return controller.needs_energy(); }, phases_[phase_].controller);
  Data& kinematics = ws_.arm_data.dynamics;
  if (!ws_.kinematics_done) forward_kinematics<double>(arm_.model(), kinematics, c.q);
  f.energy_J = has_energy ? ws_.context.energy_J
                          : link_energy_after_kinematics<double>(arm_, ws_.arm_data, c.q, c.qd, c.theta) -
                                plant_.potential_at_equilibrium_J;
  const std::optional<double> law_damping = std::visit(
      [](const auto& controller) { return controller.reported_link_damping_Nms_rad(); }, phases_[phase_].controller);
  f.link_damping_Nms_rad = ws_.damping_override ? ws_.link_damping_Nms_rad
                           : law_damping       ? *law_damping
                                               : (plant_.link_friction_Nms_rad.size() ? plant_.link_friction_Nms_rad(0) : 0.0);
  f.p_WTcp_W = frame_placement_after_kinematics<double>(arm_.model(), kinematics, arm_.robot.tcp_frame).translation;
  f.contact_force_N = plant_.plate ? ws_.contact.force_N : 0.0;
}

void ClosedLoop::init_plate_flags(const Eigen::Ref<const Eigen::VectorXd>& x) {
  if (!plant_.plate) return;
  x_values_ = x;
  const int n = layout_.n;
  PlateContact<double>& contact = ws_.contact;
  plate_contact(arm_.model(), ws_.arm_data.dynamics, arm_.robot.tcp_frame, *plant_.plate,
                x_values_.segment(layout_.q(), n), x_values_.segment(layout_.qd(), n), false, contact);
  below_plate_ = contact.distance_m < 0.0;
  plate_pushing_ = contact.push_sign > 0.0;
}

void ClosedLoop::root_values(double t, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> g) {
  const int n = layout_.n;
  const auto q = x.segment(layout_.q(), n);
  const auto qd = x.segment(layout_.qd(), n);
  const auto theta = x.segment(layout_.theta(), n);
  const PlateContact<double>* contact = nullptr;
  bool demand_done = false;
  for (std::size_t k = 0; k < roots_.size(); ++k) {
    const RootSpec& root = roots_[k];
    switch (root.kind) {
      case RootKind::phase_switch:
        g(k) = t - phases_[root.index].start_s;
        break;
      case RootKind::plate_surface:
      case RootKind::plate_push:
        if (!contact) contact = &plate_contact_at(x);
        g(k) = root.kind == RootKind::plate_surface ? contact->distance_m : contact->push_sign;
        break;
      case RootKind::joint_lower:
        g(k) = q(root.index) - arm_.model().bodies[root.index].lower;
        break;
      case RootKind::joint_upper:
        g(k) = arm_.model().bodies[root.index].upper - q(root.index);
        break;
      case RootKind::deflection_lower:
        g(k) = theta(root.index) - q(root.index) - arm_.deflection_bounds[root.index].lower_rad;
        break;
      case RootKind::deflection_upper:
        g(k) = arm_.deflection_bounds[root.index].upper_rad - (theta(root.index) - q(root.index));
        break;
      case RootKind::rest_point:
        g(k) = modal_direction_.dot(qd);
        break;
      case RootKind::torque_upper:
      case RootKind::torque_lower: {
        if (!demand_done) {
          x_values_ = x;
          evaluate<double>(t, x_values_, ws_, false);
          demand_done = true;
        }
        // Locked motors have no limit: a constant positive g never crosses.
        const double demand = motors_locked() ? 0.0 : ws_.u_demand_Nm(root.index);
        const double limit = plant_.torque_limit_Nm(root.index);
        g(k) = root.kind == RootKind::torque_upper ? limit - demand : demand + limit;
        break;
      }
    }
  }
}

std::vector<Saturation> ClosedLoop::saturation_at(double t, const Eigen::Ref<const Eigen::VectorXd>& x) {
  const int n = layout_.n;
  std::vector<Saturation> wanted(n, Saturation::none);
  if (motors_locked()) return wanted;
  x_values_ = x;
  evaluate<double>(t, x_values_, ws_, false);
  for (int i = 0; i < n; ++i) {
    const double limit = plant_.torque_limit_Nm(i), demand = ws_.u_demand_Nm(i);
    if (demand > limit) wanted[i] = Saturation::upper;
    else if (demand < -limit) wanted[i] = Saturation::lower;
  }
  return wanted;
}

template struct LoopWorkspace<double>;
template struct LoopWorkspace<AdScalar>;

}  // namespace nnm
