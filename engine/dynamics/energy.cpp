#include "engine/dynamics/energy.hpp"

#include "engine/dynamics/autodiff.hpp"
#include "engine/dynamics/kinematics.hpp"

namespace nnm {

template <class S>
S kinetic_energy(const Model& model, DataTpl<S>& data, const ConstVectorRef<S>& q, const ConstVectorRef<S>& v) {
  forward_kinematics<S>(model, data, q);
  return kinetic_energy_after_kinematics<S>(model, data, v);
}

template <class S>
S gravity_potential_energy_after_kinematics(const Model& model, const DataTpl<S>& data) {
  const Eigen::Vector3<S> gravity_W = model.gravity_W.cast<S>();
  S energy(0);
  for (int i = 0; i < model.dof(); ++i) {
    const BodyInertia& inertia = model.bodies[i].inertia;
    const Eigen::Vector3<S> p_WBcm = data.X_WB[i].apply(inertia.p_BoBcm_B.cast<S>());
    energy -= S(inertia.mass_kg) * gravity_W.dot(p_WBcm);
  }
  return energy;
}

template <class S>
S gravity_potential_energy(const Model& model, DataTpl<S>& data, const ConstVectorRef<S>& q) {
  forward_kinematics<S>(model, data, q);
  return gravity_potential_energy_after_kinematics<S>(model, data);
}

namespace {

// 2 T of one body, m |v_cm|^2 + omega_B^T I_cm omega_B, from its own inertia (no world inertia I_W) on scalars, the loops
// unrolled (Eigen's 3x3 expressions here were out of line at -O2, as in kinematics.cpp).
template <class S>
S twice_kinetic_energy(const BodyInertia& inertia, const RigidTransform<S>& X_WB, const SpatialVector<S>& v_W) {
  const Eigen::Matrix3<S>& R = X_WB.rotation;
  const Eigen::Vector3d& p_cm_B = inertia.p_BoBcm_B;
  S p_cm[3], omega_B[3];
#pragma GCC unroll 3
  for (int r = 0; r < 3; ++r) {
    p_cm[r] = X_WB.translation(r) + R(r, 0) * p_cm_B(0) + R(r, 1) * p_cm_B(1) + R(r, 2) * p_cm_B(2);
    omega_B[r] = R(0, r) * v_W(3) + R(1, r) * v_W(4) + R(2, r) * v_W(5);
  }
  // v_cm = v_O + omega x p_cm: the velocity of the world origin's point carried to the centre of mass.
  const S v_cm[3] = {v_W(0) + v_W(4) * p_cm[2] - v_W(5) * p_cm[1], v_W(1) + v_W(5) * p_cm[0] - v_W(3) * p_cm[2],
                     v_W(2) + v_W(3) * p_cm[1] - v_W(4) * p_cm[0]};
  S twice_energy = S(inertia.mass_kg) * (v_cm[0] * v_cm[0] + v_cm[1] * v_cm[1] + v_cm[2] * v_cm[2]);
  const Eigen::Matrix3d& I_cm = inertia.I_Bcm_B;
#pragma GCC unroll 3
  for (int r = 0; r < 3; ++r)
    twice_energy += omega_B[r] * (I_cm(r, 0) * omega_B[0] + I_cm(r, 1) * omega_B[1] + I_cm(r, 2) * omega_B[2]);
  return twice_energy;
}

}  // namespace

template <class S>
S kinetic_energy_after_kinematics(const Model& model, DataTpl<S>& data, const ConstVectorRef<S>& v) {
  S twice_energy(0);
  for (int i = 0; i < model.dof(); ++i) {
    const int parent = model.bodies[i].parent;
    const SpatialVector<S> S_qd = data.S_W[i] * v(i);
    data.v_W[i] = parent < 0 ? S_qd : SpatialVector<S>(data.v_W[parent] + S_qd);
    twice_energy += twice_kinetic_energy<S>(model.bodies[i].inertia, data.X_WB[i], data.v_W[i]);
  }
  return S(0.5) * twice_energy;
}

#define NNM_INSTANTIATE_ENERGY(S)                                                                              \
  template S kinetic_energy<S>(const Model&, DataTpl<S>&, const ConstVectorRef<S>&, const ConstVectorRef<S>&); \
  template S gravity_potential_energy<S>(const Model&, DataTpl<S>&, const ConstVectorRef<S>&);                \
  template S gravity_potential_energy_after_kinematics<S>(const Model&, const DataTpl<S>&);                     \
  template S kinetic_energy_after_kinematics<S>(const Model&, DataTpl<S>&, const ConstVectorRef<S>&);
NNM_INSTANTIATE_ENERGY(double)
NNM_INSTANTIATE_ENERGY(AdScalar)
#undef NNM_INSTANTIATE_ENERGY

}  // namespace nnm
