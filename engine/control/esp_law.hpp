#pragma once
// Elastic Structure Preserving control (Keppler et al., IEEE T-RO 2018; physics.md 3.6) for a desired link trajectory
// q_d(t) in C^4. With q~ = q - q_d and the new motor coordinate eta from psi(theta - q) = psi(eta - q) + tau_c,
// tau_c = g(q) + M(q) q_d'' + C(q, q') q_d' - D q~' (+ D_l q'), the closed loop is
//   M q~'' + (C + D) q~' = psi(eta~ - q~) + tau_ext,   B eta~'' + psi(eta~ - q~) = -K_theta eta~ - D_theta eta~',
// eta~ = eta - q_d, by u = tau_c + B q_d'' - K_theta eta~ - D_theta eta~' + B xi'' (+ D_m theta'), xi = theta - eta.
// xi'' holds theta'' (nonlinear springs): substituting theta'' from (2) leaves a diagonal linear equation for u.
#include <Eigen/Core>

#include "engine/control/control_context.hpp"
#include "engine/dynamics/autodiff.hpp"
#include "engine/dynamics/data.hpp"
#include "engine/plant/elastic_arm.hpp"
#include "engine/control/esp_gains.hpp"

namespace nnm {

// The model the law inverts: the arm, B and the friction it knows (zero unless gains.compensate_friction).
struct EspModel {
  const ElasticArm* arm = nullptr;
  Eigen::VectorXd motor_inertia_kgm2;
  Eigen::VectorXd motor_friction_Nms_rad;
  Eigen::VectorXd link_friction_Nms_rad;
};

class EspLaw {
 public:
  EspLaw(EspModel model, const EspGains& gains);

  // u at c (c.qdd, c.qddd and c.link_jets set) for the desired derivatives q_d .. q_d'''' (columns 0..4 of desired, n x 5).
  Eigen::VectorXd input(const ControlContext<double>& c, const Eigen::Ref<const Eigen::MatrixXd>& desired);

  // The same value for the Jacobian pass. Its derivatives keep the motor-side feedback -K_theta theta -
  // (D_theta - D_m) theta' only: tau_c'' and xi'' depend on the state through third derivatives of the dynamics, which
  // the integrator's Newton iteration does not need (they are not stiff; the PD-free closed loop is mild).
  AdVector input(const ControlContext<AdScalar>& c, const Eigen::Ref<const Eigen::MatrixXd>& desired);

  // The link damping D of the following inputs (the energy-regulating hybrid changes it online).
  void set_link_damping(double damping_Nms_rad) { gains_.link_damping_Nms_rad = damping_Nms_rad; }

  // tau_c and its first two time derivatives at the last input() (columns 0..2), for tests.
  const Eigen::MatrixXd& compensation_jet() const { return tau_c_jet_; }

 private:
  EspModel model_;
  EspGains gains_;
  Eigen::VectorX<TimeJet2> v_jet_, vd_jet_, ad_jet_, tau_c_jets_;
  Eigen::MatrixXd tau_c_jet_;
  ControlContext<double> values_;
};

}  // namespace nnm
