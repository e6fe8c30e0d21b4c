#include "engine/control/esp_law.hpp"

#include "engine/control/spring_inverse.hpp"
#include "engine/control/time_jet.hpp"
#include "engine/dynamics/kinematics.hpp"

namespace nnm {
namespace {

using JetVector = Eigen::VectorX<TimeJet2>;
using SpatialJet = SpatialVector<TimeJet2>;

// (a + b) / 2, the mean of two polarized products.
SpatialJet mean(const SpatialJet& a, const SpatialJet& b) {
  SpatialJet m;
  for (int k = 0; k < 6; ++k) m(k) = {0.5 * (a(k).x + b(k).x), 0.5 * (a(k).x_d1 + b(k).x_d1), 0.5 * (a(k).x_d2 + b(k).x_d2)};
  return m;
}

// M(q) a + B(v, w) + g(q) after forward_kinematics at q, B the symmetric bilinear form of the velocity terms
// (B(v, v) = C(q, v) v): RNEA with its velocity products polarized, 1/2 (V x S w + W x S v) and 1/2 (V x* I W +
// W x* I V), V and W the bodies' velocities from v and w (in data.v_W and w_W). One pass for what polarization of
// rnea took three (and three inertia rotations).
const JetVector& bilinear_rnea(const Model& model, DataTpl<TimeJet2>& data, std::vector<SpatialJet>& w_W,
                               const JetVector& v, const JetVector& w, const JetVector& a) {
  using Jet = TimeJet2;
  SpatialJet a_base = SpatialJet::Zero();
  a_base.head<3>() = -model.gravity_W.cast<Jet>();  // gravity as an upward base acceleration (Featherstone 5.3)
  for (int i = 0; i < model.dof(); ++i) {
    const int parent = model.bodies[i].parent;
    const SpatialJet S_v = data.S_W[i] * v(i), S_w = data.S_W[i] * w(i);
    data.v_W[i] = parent < 0 ? S_v : SpatialJet(data.v_W[parent] + S_v);
    w_W[i] = parent < 0 ? S_w : SpatialJet(w_W[parent] + S_w);
    data.a_W[i] = (parent < 0 ? a_base : data.a_W[parent]) + data.S_W[i] * a(i) +
                  mean(cross_motion<Jet>(data.v_W[i], S_w), cross_motion<Jet>(w_W[i], S_v));
    const SpatialInertia<Jet> inertia_W =
        SpatialInertia<Jet>::from_body(model.bodies[i].inertia).expressed_in(data.X_WB[i]);
    data.f_W[i] = inertia_W.momentum(data.a_W[i]) + mean(cross_force<Jet>(data.v_W[i], inertia_W.momentum(w_W[i])),
                                                         cross_force<Jet>(w_W[i], inertia_W.momentum(data.v_W[i])));
  }
  for (int i = model.dof() - 1; i >= 0; --i) {
    data.tau(i) = data.S_W[i].dot(data.f_W[i]);
    const int parent = model.bodies[i].parent;
    if (parent >= 0) data.f_W[parent] += data.f_W[i];
  }
  return data.tau;
}

}  // namespace

EspLaw::EspLaw(EspModel model, const EspGains& gains)
    : model_(std::move(model)),
      gains_(gains),
      jet_data_(model_.arm->model()),
      q_jet_(model_.arm->dof()),
      v_jet_(model_.arm->dof()),
      vd_jet_(model_.arm->dof()),
      ad_jet_(model_.arm->dof()),
      tau_c_jets_(model_.arm->dof()),
      w_W_(model_.arm->dof()),
      tau_c_jet_(model_.arm->dof(), 3),
      values_(model_.arm->dof()) {
  if (!gains.compensate_friction) {
    model_.motor_friction_Nms_rad.setZero();
    model_.link_friction_Nms_rad.setZero();
  }
}

Eigen::VectorXd EspLaw::input(const ControlContext<double>& c, const Eigen::Ref<const Eigen::MatrixXd>& desired) {
  const int n = model_.arm->dof();
  const Model& rigid = model_.arm->model();
  for (int i = 0; i < n; ++i) {
    q_jet_(i) = time_jet(c.q(i), c.qd(i), c.qdd(i));
    v_jet_(i) = time_jet(c.qd(i), c.qdd(i), c.qddd(i));
    vd_jet_(i) = time_jet(desired(i, 1), desired(i, 2), desired(i, 3));
    ad_jet_(i) = time_jet(desired(i, 2), desired(i, 3), desired(i, 4));
  }
  // tau_c = M(q) q_d'' + C(q, q') q_d' + g(q) - D (q' - q_d') + D_l q', along the motion, with C(q, v) w the
  // symmetric bilinear Christoffel form B(v, w) (the value the three-pass polarization of rnea gave).
  forward_kinematics<TimeJet2>(rigid, jet_data_, q_jet_);
  JetVector& tau_c = tau_c_jets_;
  tau_c = bilinear_rnea(rigid, jet_data_, w_W_, v_jet_, vd_jet_, ad_jet_);
  for (int i = 0; i < n; ++i) {
    tau_c(i) -= gains_.link_damping_Nms_rad * (v_jet_(i) - vd_jet_(i));
    tau_c(i) += model_.link_friction_Nms_rad(i) * v_jet_(i);
    tau_c_jet_.row(i) << jet_value(tau_c(i)), jet_d1(tau_c(i)), jet_d2(tau_c(i));
  }

  Eigen::VectorXd u(n);
  for (int i = 0; i < n; ++i) {
    const ElasticElement& element = model_.arm->elements[i];
    const double B = model_.motor_inertia_kgm2(i), D_m = model_.motor_friction_Nms_rad(i);
    const double phi = c.theta(i) - c.q(i), phi_d1 = c.thetad(i) - c.qd(i);
    const SpringLocal at_phi = spring_local(element, phi);
    // e = eta - q = psi^-1(w), w = psi(phi) - tau_c; w'' still lacks psi'(phi) phi'', which holds theta''.
    const double w = at_phi.torque_Nm - tau_c_jet_(i, 0);
    const double w_d1 = at_phi.stiffness_Nm_rad * phi_d1 - tau_c_jet_(i, 1);
    const double w_d2_known = at_phi.curvature_Nm_rad2 * phi_d1 * phi_d1 - tau_c_jet_(i, 2);
    const double e = spring_deflection_for_torque(element, w);
    const SpringLocal at_e = spring_local(element, e);
    const double k_e = at_e.stiffness_Nm_rad;
    const double e_d1 = w_d1 / k_e;
    // xi'' = phi'' - e'' = a phi'' + r with a = 1 - psi'(phi) / psi'(e), from e'' = (w'' - psi''(e) e'^2) / psi'(e).
    const double a = 1.0 - at_phi.stiffness_Nm_rad / k_e;
    const double r = -(w_d2_known - at_e.curvature_Nm_rad2 * e_d1 * e_d1) / k_e;
    const double eta_error = c.q(i) + e - desired(i, 0);
    const double eta_error_d1 = c.qd(i) + e_d1 - desired(i, 1);
    const double base = tau_c_jet_(i, 0) + B * desired(i, 2) - gains_.motor_stiffness_Nm_rad * eta_error -
                        gains_.motor_damping_Nms_rad * eta_error_d1 + D_m * c.thetad(i);
    // u = base + B (a (theta'' - q'') + r), theta'' = (u - D_m theta' - psi(phi)) / B; solve for u.
    u(i) = (base - a * (D_m * c.thetad(i) + at_phi.torque_Nm + B * c.qdd(i)) + B * r) * k_e / at_phi.stiffness_Nm_rad;
  }
  return u;
}

AdVector EspLaw::input(const ControlContext<AdScalar>& c, const Eigen::Ref<const Eigen::MatrixXd>& desired) {
  const int n = model_.arm->dof();
  values_.t_s = c.t_s;
  for (int i = 0; i < n; ++i) {
    values_.q(i) = c.q(i).value();
    values_.qd(i) = c.qd(i).value();
    values_.theta(i) = c.theta(i).value();
    values_.thetad(i) = c.thetad(i).value();
    values_.psi_Nm(i) = c.psi_Nm(i).value();
    values_.qdd(i) = c.qdd(i).value();
  }
  values_.qddd = c.qddd;
  const Eigen::VectorXd u = input(values_, desired);
  AdVector u_ad(n);
  for (int i = 0; i < n; ++i) {
    const double feedback_d1 = gains_.motor_damping_Nms_rad - model_.motor_friction_Nms_rad(i);
    u_ad(i) = AdScalar(u(i), -gains_.motor_stiffness_Nm_rad * c.theta(i).derivatives() -
                                 feedback_d1 * c.thetad(i).derivatives());
  }
  return u_ad;
}

}  // namespace nnm
