#include "engine/dynamics/rnea.hpp"

#include "engine/dynamics/autodiff.hpp"
#include "engine/dynamics/kinematics.hpp"

namespace nnm {
namespace {

// RNEA's backward pass over the body forces data.f_W (each added to its parent's): tau_i = S_i . f_i, in data.tau.
template <class S>
const Eigen::VectorX<S>& rnea_backward_pass(const Model& model, DataTpl<S>& data) {
  for (int i = model.dof() - 1; i >= 0; --i) {
    data.tau(i) = data.S_W[i].dot(data.f_W[i]);
    const int parent = model.bodies[i].parent;
    if (parent >= 0) data.f_W[parent] += data.f_W[i];
  }
  return data.tau;
}

}  // namespace

template <class S>
const Eigen::VectorX<S>& rnea_after_kinematics(const Model& model, DataTpl<S>& data, const ConstVectorRef<S>& v,
                                               const ConstVectorRef<S>& a) {
  // Gravity enters as an upward acceleration of the base (Featherstone 5.3).
  SpatialVector<S> a_base = SpatialVector<S>::Zero();
  a_base.template head<3>() = -model.gravity_W.cast<S>();
  for (int i = 0; i < model.dof(); ++i) {
    const int parent = model.bodies[i].parent;
    const SpatialVector<S> S_qd = data.S_W[i] * v(i);
    data.v_W[i] = parent < 0 ? S_qd : SpatialVector<S>(data.v_W[parent] + S_qd);
    data.a_W[i] = (parent < 0 ? a_base : data.a_W[parent]) + data.S_W[i] * a(i) + cross_motion<S>(data.v_W[i], S_qd);
    const SpatialInertia<S> inertia_W =
        SpatialInertia<S>::from_body(model.bodies[i].inertia).expressed_in(data.X_WB[i]);
    data.f_W[i] = inertia_W.momentum(data.a_W[i]) + cross_force<S>(data.v_W[i], inertia_W.momentum(data.v_W[i]));
  }
  return rnea_backward_pass<S>(model, data);
}

template <class S>
const Eigen::VectorX<S>& rnea(const Model& model, DataTpl<S>& data, const ConstVectorRef<S>& q,
                              const ConstVectorRef<S>& v, const ConstVectorRef<S>& a) {
  forward_kinematics<S>(model, data, q);
  return rnea_after_kinematics<S>(model, data, v, a);
}

template <class S>
const Eigen::VectorX<S>& gravity_torque(const Model& model, DataTpl<S>& data, const ConstVectorRef<S>& q) {
  return rnea<S>(model, data, q, data.zero_n, data.zero_n);
}

template <class S>
const Eigen::VectorX<S>& nonlinear_effects(const Model& model, DataTpl<S>& data, const ConstVectorRef<S>& q,
                                           const ConstVectorRef<S>& v) {
  return rnea<S>(model, data, q, v, data.zero_n);
}

#define NNM_INSTANTIATE_RNEA(S)                                                                                \
  template const Eigen::VectorX<S>& rnea<S>(const Model&, DataTpl<S>&, const ConstVectorRef<S>&,              \
                                            const ConstVectorRef<S>&, const ConstVectorRef<S>&);              \
  template const Eigen::VectorX<S>& rnea_after_kinematics<S>(const Model&, DataTpl<S>&, const ConstVectorRef<S>&, \
                                                             const ConstVectorRef<S>&);                       \
  template const Eigen::VectorX<S>& gravity_torque<S>(const Model&, DataTpl<S>&, const ConstVectorRef<S>&);   \
  template const Eigen::VectorX<S>& nonlinear_effects<S>(const Model&, DataTpl<S>&, const ConstVectorRef<S>&, \
                                                         const ConstVectorRef<S>&);
NNM_INSTANTIATE_RNEA(double)
NNM_INSTANTIATE_RNEA(AdScalar)
NNM_INSTANTIATE_RNEA(TimeJet2)
#undef NNM_INSTANTIATE_RNEA

}  // namespace nnm
