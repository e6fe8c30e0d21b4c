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

template <class S>
S kinetic_energy_after_kinematics(const Model& model, DataTpl<S>& data, const ConstVectorRef<S>& v) {
  S twice_energy(0);
  for (int i = 0; i < model.dof(); ++i) {
    const int parent = model.bodies[i].parent;
    const SpatialVector<S> S_qd = data.S_W[i] * v(i);
    data.v_W[i] = parent < 0 ? S_qd : SpatialVector<S>(data.v_W[parent] + S_qd);
    // m |v_cm|^2 + omega_B^T I_cm omega_B from the body's own inertia: no world inertia I_W needed.
    const BodyInertia& inertia = model.bodies[i].inertia;
    const RigidTransform<S>& X_WB = data.X_WB[i];
    const Eigen::Vector3<S> omega_W = data.v_W[i].template tail<3>();
    const Eigen::Vector3<S> p_WBcm = X_WB.apply(inertia.p_BoBcm_B.cast<S>());
    const Eigen::Vector3<S> v_WBcm = data.v_W[i].template head<3>() + omega_W.cross(p_WBcm);
    const Eigen::Vector3<S> omega_B = X_WB.rotation.transpose() * omega_W;
    twice_energy += S(inertia.mass_kg) * v_WBcm.squaredNorm() + omega_B.dot(inertia.I_Bcm_B.cast<S>() * omega_B);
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
