#pragma once
// Forward dynamics by the articulated-body algorithm (chains and trees).
#include "engine/dynamics/data.hpp"
#include "engine/model/model.hpp"

namespace nnm {

// qdd = M(q)^-1 (tau - C(q, v) v - g(q)), in data.qdd.
template <class S>
const Eigen::VectorX<S>& aba(const Model& model, DataTpl<S>& data, const ConstVectorRef<S>& q,
                             const ConstVectorRef<S>& v, const ConstVectorRef<S>& tau);

// The same after position_stage at q (data.X_WB, S_W, I_W); leaves the body velocities and accelerations in data.v_W and
// data.a_W (gravity as a base acceleration, as rnea's).
template <class S>
const Eigen::VectorX<S>& aba_at_position_stage(const Model& model, DataTpl<S>& data, const ConstVectorRef<S>& v,
                                               const ConstVectorRef<S>& tau);

}  // namespace nnm
