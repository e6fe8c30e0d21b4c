#include "engine/control/non_modal.hpp"

#include <cmath>
#include <numbers>

#include "engine/control/spring_inverse.hpp"
#include "engine/control/time_jet.hpp"
#include "engine/dynamics/rnea.hpp"

namespace nnm {

NonModal::NonModal(const ElasticArm* arm, Eigen::VectorXd q_plus_rad, Eigen::VectorXd q_minus_rad, double period_s,
                   MotorPd pd, Eigen::VectorXd motor_inertia_kgm2, Eigen::VectorXd motor_friction_Nms_rad,
                   Eigen::VectorXd link_friction_Nms_rad)
    : arm_(arm),
      centre_rad_(0.5 * (q_plus_rad + q_minus_rad)),
      amplitude_rad_(0.5 * (q_plus_rad - q_minus_rad)),
      omega_rad_s_(2.0 * std::numbers::pi / period_s),
      pd_(std::move(pd)),
      motor_inertia_kgm2_(std::move(motor_inertia_kgm2)),
      motor_friction_Nms_rad_(std::move(motor_friction_Nms_rad)),
      link_friction_Nms_rad_(std::move(link_friction_Nms_rad)),
      jet_data_(arm->model()),
      q_jet_(arm->dof()),
      v_jet_(arm->dof()),
      a_jet_(arm->dof()) {
  const int n = arm->dof();
  reference_ = {Eigen::VectorXd(n), Eigen::VectorXd(n), Eigen::VectorXd(n), Eigen::VectorXd(n)};
}

const NonModalReference& NonModal::reference(double t_s) {
  const int n = arm_->dof();
  const double w = omega_rad_s_, c = std::cos(w * t_s), s = std::sin(w * t_s);
  // d^m/dt^m of cos(w t), m = 0..4.
  const double cos_derivatives[5] = {c, -w * s, -w * w * c, w * w * w * s, w * w * w * w * c};
  for (int i = 0; i < n; ++i) {
    const double A = amplitude_rad_(i);
    q_jet_(i) = time_jet(centre_rad_(i) + A * c, A * cos_derivatives[1], A * cos_derivatives[2]);
    v_jet_(i) = time_jet(A * cos_derivatives[1], A * cos_derivatives[2], A * cos_derivatives[3]);
    a_jet_(i) = time_jet(A * cos_derivatives[2], A * cos_derivatives[3], A * cos_derivatives[4]);
  }
  const Eigen::VectorX<TimeJet2>& tau_rigid = rnea<TimeJet2>(arm_->model(), jet_data_, q_jet_, v_jet_, a_jet_);
  for (int i = 0; i < n; ++i) {
    const TimeJet2 tau = tau_rigid(i) + link_friction_Nms_rad_(i) * v_jet_(i);
    const SpringInverseJet e = spring_inverse_jet(arm_->elements[i], jet_value(tau), jet_d1(tau), jet_d2(tau));
    const double q_r = jet_value(q_jet_(i)), q_r_d1 = jet_d1(q_jet_(i)), q_r_d2 = jet_d2(q_jet_(i));
    reference_.q_r_rad(i) = q_r;
    reference_.theta_d_rad(i) = q_r + e.e_rad;
    reference_.theta_d_d1_rad_s(i) = q_r_d1 + e.e_d1_rad_s;
    const double theta_d_d2 = q_r_d2 + e.e_d2_rad_s2;
    reference_.feedforward_Nm(i) = jet_value(tau) + motor_inertia_kgm2_(i) * theta_d_d2 +
                                   motor_friction_Nms_rad_(i) * reference_.theta_d_d1_rad_s(i);
  }
  return reference_;
}

}  // namespace nnm
