#pragma once
// Kinetic and gravitational potential energy of the rigid bodies.
#include "engine/dynamics/data.hpp"
#include "engine/model/model.hpp"

namespace nnm {

// T = 1/2 v^T M(q) v [J].
template <class S>
S kinetic_energy(const Model& model, DataTpl<S>& data, const ConstVectorRef<S>& q, const ConstVectorRef<S>& v);

// V_g = -sum_i m_i gravity_W^T p_WBcm_i [J], zero with every centre of mass at the world origin; g(q) = dV_g/dq.
template <class S>
S gravity_potential_energy(const Model& model, DataTpl<S>& data, const ConstVectorRef<S>& q);

// The same two after forward_kinematics at q (data.X_WB, S_W; not the position stage's I_W, which only ABA and CRBA
// need); kinetic_energy_after_kinematics leaves the body velocities in data.v_W.
template <class S>
S kinetic_energy_after_kinematics(const Model& model, DataTpl<S>& data, const ConstVectorRef<S>& v);
template <class S>
S gravity_potential_energy_after_kinematics(const Model& model, const DataTpl<S>& data);

}  // namespace nnm
