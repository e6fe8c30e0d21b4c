#pragma once
// The elastic-joint arm at one stiffness preset and its link-side dynamics, physics.md eq. (1), templated on the scalar
// (double, AdScalar). The motor side (eq. 2) and the locked-motor conservative system (eq. 4) build on these.
#include <Eigen/Core>
#include <vector>

#include "engine/dynamics/autodiff.hpp"
#include "engine/dynamics/data.hpp"
#include "engine/dynamics/derivatives.hpp"
#include "engine/elastic/elastic.hpp"
#include "engine/model/robot.hpp"

namespace nnm {

// A Robot at one stiffness preset sigma (which never changes during a motion).
struct ElasticArm {
  Robot robot;
  Eigen::VectorXd sigma_rad;                        // one per joint
  std::vector<ElasticElement> elements;             // one per joint, in q order
  std::vector<DeflectionBound> deflection_bounds;   // of each element, on phi = theta - q
  int dof() const { return robot.dof(); }
  const Model& model() const { return robot.rigid; }
};

// The arm at sigma; throws InputError("sigma_deg") when sigma is outside an element's range.
ElasticArm make_elastic_arm(const Robot& robot, const Eigen::VectorXd& sigma_rad);

// Workspace of the functions below (one per thread); they do not allocate for S = double.
template <class S>
struct ElasticArmDataTpl {
  explicit ElasticArmDataTpl(const ElasticArm& arm);
  DataTpl<S> dynamics;
  Eigen::VectorX<S> phi;                 // theta - q
  Eigen::VectorX<S> psi;                 // psi(theta - q)
  Eigen::VectorX<S> tau;                 // psi - D_l q' + tau_ext
};
using ElasticArmData = ElasticArmDataTpl<double>;

// psi(theta - q) [N m], the elastic torques on the links, in data.psi (data.phi = theta - q).
template <class S>
const Eigen::VectorX<S>& elastic_torques(const ElasticArm& arm, ElasticArmDataTpl<S>& data, const ConstVectorRef<S>& q,
                                         const ConstVectorRef<S>& theta);

// q'' of eq. (1): ABA(q, q', psi(theta - q) - D_l q' + tau_ext). link_friction_Nms_rad is D_l's diagonal (e.g.
// arm.robot.link_friction_Nms_rad, or d * 1 for the link-damping controllers) and tau_ext_Nm the external joint
// torque; either may be empty (size 0) for none. Also leaves data.psi and data.tau set.
template <class S>
const Eigen::VectorX<S>& link_acceleration(const ElasticArm& arm, ElasticArmDataTpl<S>& data, const ConstVectorRef<S>& q,
                                           const ConstVectorRef<S>& v, const ConstVectorRef<S>& theta,
                                           const Eigen::Ref<const Eigen::VectorXd>& link_friction_Nms_rad,
                                           const ConstVectorRef<S>& tau_ext_Nm);

// The same after position_stage<S>(arm.model(), data.dynamics, q), sharing its kinematics and body inertias.
template <class S>
const Eigen::VectorX<S>& link_acceleration_at_position_stage(const ElasticArm& arm, ElasticArmDataTpl<S>& data,
                                                             const ConstVectorRef<S>& q, const ConstVectorRef<S>& v,
                                                             const ConstVectorRef<S>& theta,
                                                             const Eigen::Ref<const Eigen::VectorXd>& link_friction_Nms_rad,
                                                             const ConstVectorRef<S>& tau_ext_Nm);

// The same in AD scalars by the analytical derivatives of ABA (dynamics/derivatives.hpp) instead of ABA in AD: q'' at
// the values, its directions those of q, q' and the torque chained through dq''/dq, dq''/dq' and M^-1. No kinematics
// needed before it; work is the derivatives' workspace (the closed loop's Jacobian: 230 000 instructions of AD ABA on
// the 4-DOF arm, the analytical route a few thousand).
const AdVector& link_acceleration_by_derivatives(const ElasticArm& arm, ElasticArmDataTpl<AdScalar>& data,
                                                 ForwardDynamicsDerivativesData& work,
                                                 const ConstVectorRef<AdScalar>& q, const ConstVectorRef<AdScalar>& v,
                                                 const ConstVectorRef<AdScalar>& theta,
                                                 const Eigen::Ref<const Eigen::VectorXd>& link_friction_Nms_rad,
                                                 const ConstVectorRef<AdScalar>& tau_ext_Nm);

// V(q; theta) = V_g(q) + sum_i U_i(theta_i - q_i) [J].
template <class S>
S link_potential_energy(const ElasticArm& arm, ElasticArmDataTpl<S>& data, const ConstVectorRef<S>& q,
                        const ConstVectorRef<S>& theta);

// 1/2 q'^T M(q) q' + V(q; theta) [J]: eq. (3) before subtracting V_eq (the potential at the equilibrium).
template <class S>
S link_energy(const ElasticArm& arm, ElasticArmDataTpl<S>& data, const ConstVectorRef<S>& q, const ConstVectorRef<S>& v,
              const ConstVectorRef<S>& theta);

// link_energy after forward_kinematics<S>(arm.model(), data.dynamics, q) (or the position stage).
template <class S>
S link_energy_after_kinematics(const ElasticArm& arm, ElasticArmDataTpl<S>& data, const ConstVectorRef<S>& q,
                               const ConstVectorRef<S>& v, const ConstVectorRef<S>& theta);

// psi_i'(phi_i) [N m/rad] per joint at the deflections phi.
Eigen::VectorXd elastic_stiffnesses(const ElasticArm& arm, const Eigen::Ref<const Eigen::VectorXd>& phi_rad);

}  // namespace nnm
