#include "engine/dynamics/aba.hpp"

#include "engine/dynamics/autodiff.hpp"
#include "engine/dynamics/kinematics.hpp"

namespace nnm {

// Featherstone, Rigid Body Dynamics Algorithms (2008), Table 7.1, in ground coordinates.
template <class S>
const Eigen::VectorX<S>& aba_at_position_stage(const Model& model, DataTpl<S>& data, const ConstVectorRef<S>& v,
                                               const ConstVectorRef<S>& tau) {
  const int n = model.dof();
  for (int i = 0; i < n; ++i) {
    const int parent = model.bodies[i].parent;
    const SpatialVector<S> S_qd = data.S_W[i] * v(i);
    data.v_W[i] = parent < 0 ? S_qd : SpatialVector<S>(data.v_W[parent] + S_qd);
    data.bias_a_W[i] = cross_motion<S>(data.v_W[i], S_qd);
    data.composite_W[i] = data.I_W[i];
    data.bias_f_W[i] = cross_force<S>(data.v_W[i], data.I_W[i] * data.v_W[i]);
  }
  for (int i = n - 1; i >= 0; --i) {
    const SpatialMatrix<S>& IA = data.composite_W[i];
    SpatialVector<S>& U = data.U_W[i];
    U.noalias() = IA * data.S_W[i];
    data.D[i] = data.S_W[i].dot(U);
    data.u[i] = tau(i) - data.S_W[i].dot(data.bias_f_W[i]);
    const int parent = model.bodies[i].parent;
    if (parent < 0) continue;
    // Ia = IA - U U^T / D and pa = pA + Ia c + U u / D, added to the parent without forming Ia.
    const SpatialVector<S> U_inv_D = U / data.D[i];
    const SpatialVector<S>& c = data.bias_a_W[i];
    const S u_minus_U_c = data.u[i] - U.dot(c);
    data.composite_W[parent] += IA;
    data.composite_W[parent].noalias() -= U_inv_D * U.transpose();
    data.bias_f_W[parent] += data.bias_f_W[i] + U_inv_D * u_minus_U_c;
    data.bias_f_W[parent].noalias() += IA * c;
  }
  SpatialVector<S> a_base = SpatialVector<S>::Zero();
  a_base.template head<3>() = -model.gravity_W.cast<S>();
  for (int i = 0; i < n; ++i) {
    const int parent = model.bodies[i].parent;
    const SpatialVector<S> a_pre = (parent < 0 ? a_base : data.a_W[parent]) + data.bias_a_W[i];
    data.qdd(i) = (data.u[i] - data.U_W[i].dot(a_pre)) / data.D[i];
    data.a_W[i] = a_pre + data.S_W[i] * data.qdd(i);
  }
  return data.qdd;
}

template <class S>
const Eigen::VectorX<S>& aba(const Model& model, DataTpl<S>& data, const ConstVectorRef<S>& q,
                             const ConstVectorRef<S>& v, const ConstVectorRef<S>& tau) {
  position_stage<S>(model, data, q);
  return aba_at_position_stage<S>(model, data, v, tau);
}

#define NNM_INSTANTIATE_ABA(S)                                                                                 \
  template const Eigen::VectorX<S>& aba_at_position_stage<S>(const Model&, DataTpl<S>&, const ConstVectorRef<S>&, \
                                                             const ConstVectorRef<S>&);                         \
  template const Eigen::VectorX<S>& aba<S>(const Model&, DataTpl<S>&, const ConstVectorRef<S>&,                  \
                                           const ConstVectorRef<S>&, const ConstVectorRef<S>&);
NNM_INSTANTIATE_ABA(double)
NNM_INSTANTIATE_ABA(AdScalar)
#undef NNM_INSTANTIATE_ABA

}  // namespace nnm
