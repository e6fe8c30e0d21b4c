#include "engine/plant/elastic_arm.hpp"

#include <algorithm>

#include "engine/dynamics/aba.hpp"
#include "engine/dynamics/autodiff.hpp"
#include "engine/dynamics/energy.hpp"
#include "engine/dynamics/kinematics.hpp"

namespace nnm {

ElasticArm make_elastic_arm(const Robot& robot, const Eigen::VectorXd& sigma_rad) {
  ElasticArm arm;
  arm.robot = robot;
  arm.sigma_rad = sigma_rad;
  arm.elements = elastic_elements_at(robot, sigma_rad);
  for (const ElasticElement& element : arm.elements) arm.deflection_bounds.push_back(elastic_deflection_bound(element));
  return arm;
}

template <class S>
ElasticArmDataTpl<S>::ElasticArmDataTpl(const ElasticArm& arm)
    : dynamics(arm.model()),
      phi(Eigen::VectorX<S>::Zero(arm.dof())),
      psi(Eigen::VectorX<S>::Zero(arm.dof())),
      tau(Eigen::VectorX<S>::Zero(arm.dof())) {}

template <class S>
const Eigen::VectorX<S>& elastic_torques(const ElasticArm& arm, ElasticArmDataTpl<S>& data, const ConstVectorRef<S>& q,
                                         const ConstVectorRef<S>& theta) {
  data.phi = theta - q;
  for (int i = 0; i < arm.dof(); ++i) data.psi(i) = elastic_torque<S>(arm.elements[i], data.phi(i));
  return data.psi;
}

namespace {

// data.tau = psi(theta - q) - D_l q' + tau_ext, the torque ABA takes.
template <class S>
void link_torques(const ElasticArm& arm, ElasticArmDataTpl<S>& data, const ConstVectorRef<S>& q,
                  const ConstVectorRef<S>& v, const ConstVectorRef<S>& theta,
                  const Eigen::Ref<const Eigen::VectorXd>& link_friction_Nms_rad, const ConstVectorRef<S>& tau_ext_Nm) {
  data.tau = elastic_torques<S>(arm, data, q, theta);
  if (link_friction_Nms_rad.size() > 0)
    for (int i = 0; i < arm.dof(); ++i) data.tau(i) -= link_friction_Nms_rad(i) * v(i);
  if (tau_ext_Nm.size() > 0) data.tau += tau_ext_Nm;
}

// The values of x and their AD directions as the rows of D (directions a constant lacks are zero).
void split(const ConstVectorRef<AdScalar>& x, Eigen::Ref<Eigen::VectorXd> value, Eigen::Ref<Eigen::MatrixXd> D) {
  D.setZero();
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    value(i) = x(i).value();
    if (x(i).derivatives().size() > 0) D.row(i) = x(i).derivatives().transpose();
  }
}

Eigen::Index directions(const ConstVectorRef<AdScalar>& x) {
  Eigen::Index m = 0;
  for (Eigen::Index i = 0; i < x.size(); ++i) m = std::max(m, x(i).derivatives().size());
  return m;
}

}  // namespace

template <class S>
const Eigen::VectorX<S>& link_acceleration_at_position_stage(const ElasticArm& arm, ElasticArmDataTpl<S>& data,
                                                             const ConstVectorRef<S>& q, const ConstVectorRef<S>& v,
                                                             const ConstVectorRef<S>& theta,
                                                             const Eigen::Ref<const Eigen::VectorXd>& link_friction_Nms_rad,
                                                             const ConstVectorRef<S>& tau_ext_Nm) {
  link_torques<S>(arm, data, q, v, theta, link_friction_Nms_rad, tau_ext_Nm);
  return aba_at_position_stage<S>(arm.model(), data.dynamics, v, data.tau);
}

template <class S>
const Eigen::VectorX<S>& link_acceleration(const ElasticArm& arm, ElasticArmDataTpl<S>& data, const ConstVectorRef<S>& q,
                                           const ConstVectorRef<S>& v, const ConstVectorRef<S>& theta,
                                           const Eigen::Ref<const Eigen::VectorXd>& link_friction_Nms_rad,
                                           const ConstVectorRef<S>& tau_ext_Nm) {
  position_stage<S>(arm.model(), data.dynamics, q);
  return link_acceleration_at_position_stage<S>(arm, data, q, v, theta, link_friction_Nms_rad, tau_ext_Nm);
}

const AdVector& link_acceleration_by_derivatives(const ElasticArm& arm, ElasticArmDataTpl<AdScalar>& data,
                                                 ForwardDynamicsDerivativesData& work,
                                                 const ConstVectorRef<AdScalar>& q, const ConstVectorRef<AdScalar>& v,
                                                 const ConstVectorRef<AdScalar>& theta,
                                                 const Eigen::Ref<const Eigen::VectorXd>& link_friction_Nms_rad,
                                                 const ConstVectorRef<AdScalar>& tau_ext_Nm) {
  link_torques<AdScalar>(arm, data, q, v, theta, link_friction_Nms_rad, tau_ext_Nm);
  const int n = arm.dof();
  const ConstVectorRef<AdScalar> tau = data.tau;
  const Eigen::Index m = std::max({directions(q), directions(v), directions(tau)});
  Eigen::VectorXd q_value(n), v_value(n), tau_value(n);
  Eigen::MatrixXd Dq(n, m), Dv(n, m), Dtau(n, m);
  split(q, q_value, Dq);
  split(v, v_value, Dv);
  split(tau, tau_value, Dtau);
  const ForwardDynamicsDerivatives& d = forward_dynamics_derivatives(arm.model(), work, q_value, v_value, tau_value);
  const Eigen::MatrixXd D = d.dqdd_dq * Dq + d.dqdd_dv * Dv + d.dqdd_dtau * Dtau;
  AdVector& qdd = data.dynamics.qdd;
  qdd.resize(n);
  for (int i = 0; i < n; ++i) qdd(i) = AdScalar(d.qdd(i), D.row(i).transpose());
  return qdd;
}

namespace {

// Adds the springs' energy at the deflections theta - q to energy (one spring at a time, onto a value with the AD
// directions of q).
template <class S>
void add_spring_energy(const ElasticArm& arm, const ConstVectorRef<S>& q, const ConstVectorRef<S>& theta, S& energy) {
  for (int i = 0; i < arm.dof(); ++i) energy += elastic_energy<S>(arm.elements[i], S(theta(i) - q(i)));
}

}  // namespace

template <class S>
S link_potential_energy(const ElasticArm& arm, ElasticArmDataTpl<S>& data, const ConstVectorRef<S>& q,
                        const ConstVectorRef<S>& theta) {
  S V = gravity_potential_energy<S>(arm.model(), data.dynamics, q);
  add_spring_energy<S>(arm, q, theta, V);
  return V;
}

template <class S>
S link_energy(const ElasticArm& arm, ElasticArmDataTpl<S>& data, const ConstVectorRef<S>& q, const ConstVectorRef<S>& v,
              const ConstVectorRef<S>& theta) {
  forward_kinematics<S>(arm.model(), data.dynamics, q);
  return link_energy_after_kinematics<S>(arm, data, q, v, theta);
}

template <class S>
S link_energy_after_kinematics(const ElasticArm& arm, ElasticArmDataTpl<S>& data, const ConstVectorRef<S>& q,
                               const ConstVectorRef<S>& v, const ConstVectorRef<S>& theta) {
  S energy = kinetic_energy_after_kinematics<S>(arm.model(), data.dynamics, v) +
             gravity_potential_energy_after_kinematics<S>(arm.model(), data.dynamics);
  add_spring_energy<S>(arm, q, theta, energy);
  return energy;
}

Eigen::VectorXd elastic_stiffnesses(const ElasticArm& arm, const Eigen::Ref<const Eigen::VectorXd>& phi_rad) {
  Eigen::VectorXd k(arm.dof());
  for (int i = 0; i < arm.dof(); ++i) k(i) = elastic_stiffness(arm.elements[i], phi_rad(i));
  return k;
}

#define NNM_INSTANTIATE_ELASTIC_ARM(S)                                                                                \
  template struct ElasticArmDataTpl<S>;                                                                               \
  template const Eigen::VectorX<S>& elastic_torques<S>(const ElasticArm&, ElasticArmDataTpl<S>&,                      \
                                                       const ConstVectorRef<S>&, const ConstVectorRef<S>&);           \
  template const Eigen::VectorX<S>& link_acceleration<S>(                                                             \
      const ElasticArm&, ElasticArmDataTpl<S>&, const ConstVectorRef<S>&, const ConstVectorRef<S>&,                  \
      const ConstVectorRef<S>&, const Eigen::Ref<const Eigen::VectorXd>&, const ConstVectorRef<S>&);                  \
  template S link_potential_energy<S>(const ElasticArm&, ElasticArmDataTpl<S>&, const ConstVectorRef<S>&,             \
                                      const ConstVectorRef<S>&);                                                      \
  template S link_energy<S>(const ElasticArm&, ElasticArmDataTpl<S>&, const ConstVectorRef<S>&,                       \
                            const ConstVectorRef<S>&, const ConstVectorRef<S>&);                                      \
  template const Eigen::VectorX<S>& link_acceleration_at_position_stage<S>(                                           \
      const ElasticArm&, ElasticArmDataTpl<S>&, const ConstVectorRef<S>&, const ConstVectorRef<S>&,                  \
      const ConstVectorRef<S>&, const Eigen::Ref<const Eigen::VectorXd>&, const ConstVectorRef<S>&);                  \
  template S link_energy_after_kinematics<S>(const ElasticArm&, ElasticArmDataTpl<S>&, const ConstVectorRef<S>&,      \
                                             const ConstVectorRef<S>&, const ConstVectorRef<S>&);

NNM_INSTANTIATE_ELASTIC_ARM(double)
NNM_INSTANTIATE_ELASTIC_ARM(AdScalar)
#undef NNM_INSTANTIATE_ELASTIC_ARM

}  // namespace nnm
