#include "engine/dynamics/aba.hpp"

#include <type_traits>

#include "engine/dynamics/autodiff.hpp"
#include "engine/dynamics/kinematics.hpp"

namespace nnm {

namespace {

// v x* (I v) for I = [[m 1, -[mc]], [[mc], I_o]] (the layout set_spatial_inertia_W writes): I's structure instead of a
// 6x6 product.
template <class S>
SpatialVector<S> bias_force(const SpatialMatrix<S>& I, const SpatialVector<S>& v) {
  const S mass = I(0, 0);
  const Eigen::Vector3<S> mc(I(5, 1), I(3, 2), I(4, 0));
  const auto v_linear = v.template head<3>();
  const auto omega = v.template tail<3>();
  const Eigen::Vector3<S> h_linear = mass * v_linear + omega.cross(mc);
  Eigen::Vector3<S> h_angular = mc.cross(v_linear);
  h_angular.noalias() += I.template bottomRightCorner<3, 3>() * omega;
  SpatialVector<S> f;
  f.template head<3>() = omega.cross(h_linear);
  f.template tail<3>() = omega.cross(h_angular) + v_linear.cross(h_linear);
  return f;
}

// Featherstone, Rigid Body Dynamics Algorithms (2008), Table 7.1, in ground coordinates: no transforms between bodies,
// so each pass is fixed-size 6-vector and 6x6 algebra read once per body, without temporaries.
template <class S>
const Eigen::VectorX<S>& aba_passes(const Model& model, DataTpl<S>& data, const ConstVectorRef<S>& v,
                                    const ConstVectorRef<S>& tau) {
  const int n = model.dof();
  // Velocities, velocity-product accelerations c = v_parent x S qd (S x S = 0), bias forces v x* I v; IA starts at I.
  for (int i = 0; i < n; ++i) {
    const int parent = model.bodies[i].parent;
    const SpatialVector<S>& S_i = data.S_W[i];
    const SpatialMatrix<S>& I = data.I_W[i];
    SpatialVector<S>& v_i = data.v_W[i];
    if (parent < 0) {
      v_i = S_i * v(i);
      data.bias_a_W[i].setZero();
    } else {
      const SpatialVector<S>& v_parent = data.v_W[parent];
      data.bias_a_W[i] = cross_motion<S>(v_parent, S_i) * v(i);
      v_i = v_parent + S_i * v(i);
    }
    data.composite_W[i] = I;
    data.bias_f_W[i] = bias_force<S>(I, v_i);
  }
  // Leaves first: U = IA S, D = S^T U, u = tau - S^T pA; the parent gets Ia = IA - U U^T / D and pa = pA + Ia c + U u / D.
  for (int i = n - 1; i >= 0; --i) {
    const SpatialMatrix<S>& IA = data.composite_W[i];
    const SpatialVector<S>& S_i = data.S_W[i];
    const SpatialVector<S>& c = data.bias_a_W[i];
    SpatialVector<S>& U = data.U_W[i];
    U.noalias() = IA * S_i;
    data.D[i] = S_i.dot(U);
    data.u[i] = tau(i) - S_i.dot(data.bias_f_W[i]);
    const int parent = model.bodies[i].parent;
    if (parent < 0) continue;
    const SpatialVector<S> U_inv_D = U / data.D[i];
    SpatialMatrix<S>& IA_parent = data.composite_W[parent];
    SpatialVector<S>& pA_parent = data.bias_f_W[parent];
    pA_parent += data.bias_f_W[i] + U_inv_D * data.u[i];
    // Column by column, each Ia column used twice while in registers (one inlined packet loop each).
#pragma GCC unroll 6
    for (int col = 0; col < 6; ++col) {
      const SpatialVector<S> Ia_col = IA.col(col) - U_inv_D * U(col);
      IA_parent.col(col) += Ia_col;
      pA_parent += Ia_col * c(col);
    }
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

// Flattened in doubles only: at -O2 the spatial cross products and Eigen's 3-vector cross were out-of-line calls; the
// AD instantiation flattened took gcc over 30 minutes to compile under ASan+UBSan.
[[gnu::flatten]] const Eigen::VectorXd& aba_passes_flattened(const Model& model, DataTpl<double>& data,
                                                             const ConstVectorRef<double>& v,
                                                             const ConstVectorRef<double>& tau) {
  return aba_passes<double>(model, data, v, tau);
}

}  // namespace

template <class S>
const Eigen::VectorX<S>& aba_at_position_stage(const Model& model, DataTpl<S>& data, const ConstVectorRef<S>& v,
                                               const ConstVectorRef<S>& tau) {
  if constexpr (std::is_same_v<S, double>) return aba_passes_flattened(model, data, v, tau);
  else return aba_passes<S>(model, data, v, tau);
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
