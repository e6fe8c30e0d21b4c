#pragma once
// Inverse dynamics by the recursive Newton-Euler algorithm, and its special cases.
#include "engine/dynamics/data.hpp"
#include "engine/model/model.hpp"

namespace nnm {

// tau = M(q) a + C(q, v) v + g(q), in data.tau.
template <class S>
const Eigen::VectorX<S>& rnea(const Model& model, DataTpl<S>& data, const ConstVectorRef<S>& q,
                              const ConstVectorRef<S>& v, const ConstVectorRef<S>& a);

// The same after forward_kinematics at q (data.X_WB, S_W): several passes at one q share its kinematics.
template <class S>
const Eigen::VectorX<S>& rnea_after_kinematics(const Model& model, DataTpl<S>& data, const ConstVectorRef<S>& v,
                                               const ConstVectorRef<S>& a);

// RNEA's backward pass over the body forces data.f_W (each added to its parent's): tau_i = S_i . f_i, in data.tau.
// Inline for every scalar: the link jets' passes (engine/control) share it.
template <class S>
const Eigen::VectorX<S>& rnea_backward_pass(const Model& model, DataTpl<S>& data) {
  for (int i = model.dof() - 1; i >= 0; --i) {
    data.tau(i) = data.S_W[i].dot(data.f_W[i]);
    const int parent = model.bodies[i].parent;
    if (parent >= 0) data.f_W[parent] += data.f_W[i];
  }
  return data.tau;
}

// g(q) = dV_g/dq, in data.tau.
template <class S>
const Eigen::VectorX<S>& gravity_torque(const Model& model, DataTpl<S>& data, const ConstVectorRef<S>& q);

// h(q, v) = C(q, v) v + g(q), in data.tau.
template <class S>
const Eigen::VectorX<S>& nonlinear_effects(const Model& model, DataTpl<S>& data, const ConstVectorRef<S>& q,
                                           const ConstVectorRef<S>& v);

}  // namespace nnm
