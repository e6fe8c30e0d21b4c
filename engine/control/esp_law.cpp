#include "engine/control/esp_law.hpp"

#include <stdexcept>

#include "engine/control/link_jets.hpp"
#include "engine/control/spring_inverse.hpp"
#include "engine/control/time_jet.hpp"

namespace nnm {

EspLaw::EspLaw(EspModel model, const EspGains& gains)
    : model_(std::move(model)),
      gains_(gains),
      v_jet_(model_.arm->dof()),
      vd_jet_(model_.arm->dof()),
      ad_jet_(model_.arm->dof()),
      tau_c_jets_(model_.arm->dof()),
      tau_c_jet_(model_.arm->dof(), 3),
      values_(model_.arm->dof()) {
  if (!gains.compensate_friction) {
    model_.motor_friction_Nms_rad.setZero();
    model_.link_friction_Nms_rad.setZero();
  }
}

Eigen::VectorXd EspLaw::input(const ControlContext<double>& c, const Eigen::Ref<const Eigen::MatrixXd>& desired) {
  const int n = model_.arm->dof();
  for (int i = 0; i < n; ++i) {
    v_jet_(i) = time_jet(c.qd(i), c.qdd(i), c.qddd(i));
    vd_jet_(i) = time_jet(desired(i, 1), desired(i, 2), desired(i, 3));
    ad_jet_(i) = time_jet(desired(i, 2), desired(i, 3), desired(i, 4));
  }
  // tau_c = M(q) q_d'' + C(q, q') q_d' + g(q) - D (q' - q_d') + D_l q', along the motion, with C(q, v) w the
  // symmetric bilinear Christoffel form B(v, w) (the value the three-pass polarization of rnea gave).
  if (!c.link_jets) throw std::logic_error("EspLaw::input: the context lacks the links' position stage in jets");
  Eigen::VectorX<TimeJet2>& tau_c = tau_c_jets_;
  tau_c = c.link_jets->bilinear_rnea(v_jet_, vd_jet_, ad_jet_);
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
  values_.link_jets = c.link_jets;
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
