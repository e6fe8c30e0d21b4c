#include "engine/dynamics/coriolis.hpp"

#include "engine/dynamics/autodiff.hpp"
#include "engine/dynamics/kinematics.hpp"

namespace nnm {

// C = sum_k J_k^T (I_k dJ_k/dt + B_k J_k) over bodies k, with J_k the world Jacobian of body k and the body Coriolis
// matrix B = ((v x*) I - I (v x) + ((I v) x-bar)) / 2, (f x-bar) v = v x* f (Echeandia and Wensing, 2021). B + B^T = dI/dt
// makes dM/dt = C + C^T; ((I v) x-bar) is skew and B v = v x* I v makes C v the velocity product of the RNEA.
// Grouping the sum over subtrees: C_ij = S_i^T (Ic_j dS_j + Bc_j S_j) for i an ancestor of j or j itself, and
// C_ij = S_i^T (Ic_i dS_j + Bc_i S_j) for j a strict ancestor of i, with Ic, Bc composite over each subtree.
template <class S>
const Eigen::MatrixX<S>& coriolis_matrix(const Model& model, DataTpl<S>& data, const ConstVectorRef<S>& q,
                                         const ConstVectorRef<S>& v) {
  position_stage<S>(model, data, q);
  const int n = model.dof();
  const S half(0.5);
  for (int i = 0; i < n; ++i) {
    const int parent = model.bodies[i].parent;
    const SpatialVector<S> S_qd = data.S_W[i] * v(i);
    data.v_W[i] = parent < 0 ? S_qd : SpatialVector<S>(data.v_W[parent] + S_qd);
    // dS_i/dt = v_i x S_i, as S_i is fixed in body i; kept in a_W.
    data.a_W[i] = cross_motion<S>(data.v_W[i], data.S_W[i]);
    const SpatialMatrix<S>& I6 = data.I_W[i];
    const SpatialMatrix<S> v_cross = cross_motion_matrix<S>(data.v_W[i]);
    const SpatialVector<S> h = I6 * data.v_W[i];
    data.composite_W[i] = I6;
    data.coriolis_W[i] =
        half * (-(v_cross.transpose() * I6) - I6 * v_cross + cross_force_of_motion_matrix<S>(h));
  }
  for (int i = n - 1; i >= 0; --i) {
    const int parent = model.bodies[i].parent;
    if (parent < 0) continue;
    data.composite_W[parent] += data.composite_W[i];
    data.coriolis_W[parent] += data.coriolis_W[i];
  }
  data.C.setZero();
  for (int j = 0; j < n; ++j) {
    const SpatialVector<S> F = data.composite_W[j] * data.a_W[j] + data.coriolis_W[j] * data.S_W[j];
    for (int i = j; i >= 0; i = model.bodies[i].parent) data.C(i, j) = data.S_W[i].dot(F);
    const SpatialVector<S> G_dS = data.composite_W[j] * data.S_W[j];  // Ic_j symmetric
    const SpatialVector<S> G_S = data.coriolis_W[j].transpose() * data.S_W[j];
    for (int k = model.bodies[j].parent; k >= 0; k = model.bodies[k].parent)
      data.C(j, k) = G_dS.dot(data.a_W[k]) + G_S.dot(data.S_W[k]);
  }
  return data.C;
}

template const Eigen::MatrixX<double>& coriolis_matrix<double>(const Model&, DataTpl<double>&,
                                                               const ConstVectorRef<double>&,
                                                               const ConstVectorRef<double>&);
template const Eigen::MatrixX<AdScalar>& coriolis_matrix<AdScalar>(const Model&, DataTpl<AdScalar>&,
                                                                   const ConstVectorRef<AdScalar>&,
                                                                   const ConstVectorRef<AdScalar>&);
template const Eigen::MatrixX<TimeJet2>& coriolis_matrix<TimeJet2>(const Model&, DataTpl<TimeJet2>&,
                                                                   const ConstVectorRef<TimeJet2>&,
                                                                   const ConstVectorRef<TimeJet2>&);

}  // namespace nnm
