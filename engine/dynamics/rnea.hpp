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

// g(q) = dV_g/dq, in data.tau.
template <class S>
const Eigen::VectorX<S>& gravity_torque(const Model& model, DataTpl<S>& data, const ConstVectorRef<S>& q);

// h(q, v) = C(q, v) v + g(q), in data.tau.
template <class S>
const Eigen::VectorX<S>& nonlinear_effects(const Model& model, DataTpl<S>& data, const ConstVectorRef<S>& q,
                                           const ConstVectorRef<S>& v);

}  // namespace nnm
