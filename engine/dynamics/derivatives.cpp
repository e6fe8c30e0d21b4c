#include "engine/dynamics/derivatives.hpp"

#include "engine/dynamics/aba.hpp"
#include "engine/dynamics/kinematics.hpp"

namespace nnm {

// Turning q_j moves the subtree of j as one rigid body about the screw S_j, which changes every motion and force of
// the subtree by S_j x (resp. S_j x*) except for the parts its parent's motion brings in: v by dv_dq_j, a by
// da_dq_j - v x dv_dq_j, and so each body force by I da_dq_j + B dv_dq_j. The rigid part leaves the torques of the
// subtree's own joints unchanged (S^T (S_j x* f) + (S_j x S)^T f = 0) and adds S_j x* f to what the ancestors carry.
// Varying qd_j likewise changes v by S_j and a by da_dv_j - v x S_j, so each body force by I da_dv_j + B S_j.

ForwardDynamicsDerivativesData::ForwardDynamicsDerivativesData(const Model& model)
    : data(model),
      dv_dq_W(model.dof(), SpatialVector<double>::Zero()),
      da_dq_W(model.dof(), SpatialVector<double>::Zero()),
      da_dv_W(model.dof(), SpatialVector<double>::Zero()),
      B_W(model.dof(), SpatialMatrix<double>::Zero()),
      IS_W(model.dof(), SpatialVector<double>::Zero()),
      BtS_W(model.dof(), SpatialVector<double>::Zero()),
      dF_dq_W(model.dof(), SpatialVector<double>::Zero()),
      dF_dv_W(model.dof(), SpatialVector<double>::Zero()),
      dtau_dq(Eigen::MatrixXd::Zero(model.dof(), model.dof())),
      dtau_dv(Eigen::MatrixXd::Zero(model.dof(), model.dof())),
      ldlt_M(model.dof()),
      result{Eigen::VectorXd::Zero(model.dof()), Eigen::MatrixXd::Zero(model.dof(), model.dof()),
             Eigen::MatrixXd::Zero(model.dof(), model.dof()), Eigen::MatrixXd::Zero(model.dof(), model.dof())} {}

namespace {

// Body forces f = I a + v x* I v at the motion aba left in data, the matrices B and the per-joint motion derivatives.
// Both passes flattened: their spatial cross products were out-of-line calls at -O2.
[[gnu::flatten]] void forward_pass(const Model& model, ForwardDynamicsDerivativesData& work) {
  Data& data = work.data;
  SpatialVector<double> a_base = SpatialVector<double>::Zero();
  a_base.head<3>() = -model.gravity_W;
  for (int i = 0; i < model.dof(); ++i) {
    const SpatialMatrix<double>& I = data.I_W[i];
    const SpatialVector<double>& v = data.v_W[i];
    const SpatialVector<double>& S = data.S_W[i];
    const SpatialVector<double> h = I * v;
    data.f_W[i].noalias() = I * data.a_W[i];
    data.f_W[i] += cross_force<double>(v, h);
    data.composite_W[i] = I;
    // (v x*) I - I (v x) = P + P^T with P = (v x*) I, as I is symmetric and (v x)^T = -(v x*).
    SpatialMatrix<double>& B = work.B_W[i];
    for (int c = 0; c < 6; ++c) B.col(c) = cross_force<double>(v, I.col(c));
    B += B.transpose().eval();
    B += cross_force_of_motion_matrix<double>(h);
    work.da_dv_W[i] = cross_motion<double>(v, S);
    const int parent = model.bodies[i].parent;
    if (parent < 0) {
      work.dv_dq_W[i].setZero();
      work.da_dq_W[i] = cross_motion<double>(a_base, S);
      continue;
    }
    const SpatialVector<double>& v_parent = data.v_W[parent];
    work.dv_dq_W[i] = cross_motion<double>(v_parent, S);
    work.da_dq_W[i] = cross_motion<double>(data.a_W[parent], S) + cross_motion<double>(v_parent, work.dv_dq_W[i]);
    work.da_dv_W[i] += work.dv_dq_W[i];
  }
}

// Composites over each subtree, leaves first; M, drnea/dq and drnea/dv of joint k and each of its ancestors j.
[[gnu::flatten]] void backward_pass(const Model& model, ForwardDynamicsDerivativesData& work) {
  Data& data = work.data;
  for (int k = model.dof() - 1; k >= 0; --k) {
    const SpatialMatrix<double>& Ic = data.composite_W[k];
    const SpatialMatrix<double>& Bc = work.B_W[k];
    const SpatialVector<double>& S = data.S_W[k];
    SpatialVector<double>& IS = work.IS_W[k];
    SpatialVector<double>& BtS = work.BtS_W[k];
    SpatialVector<double>& dF_dq = work.dF_dq_W[k];
    SpatialVector<double>& dF_dv = work.dF_dv_W[k];
    IS.noalias() = Ic * S;
    BtS.noalias() = Bc.transpose() * S;
    dF_dq.noalias() = Bc * work.dv_dq_W[k];
    dF_dq.noalias() += Ic * work.da_dq_W[k];
    dF_dv.noalias() = Bc * S;
    dF_dv.noalias() += Ic * work.da_dv_W[k];
    data.M(k, k) = S.dot(IS);
    work.dtau_dq(k, k) = S.dot(dF_dq);
    work.dtau_dv(k, k) = S.dot(dF_dv);
    dF_dq += cross_force<double>(S, data.f_W[k]);
    for (int j = model.bodies[k].parent; j >= 0; j = model.bodies[j].parent) {
      const SpatialVector<double>& S_j = data.S_W[j];
      data.M(j, k) = S_j.dot(IS);
      data.M(k, j) = data.M(j, k);
      work.dtau_dq(j, k) = S_j.dot(dF_dq);
      work.dtau_dq(k, j) = IS.dot(work.da_dq_W[j]) + BtS.dot(work.dv_dq_W[j]);
      work.dtau_dv(j, k) = S_j.dot(dF_dv);
      work.dtau_dv(k, j) = IS.dot(work.da_dv_W[j]) + BtS.dot(S_j);
    }
    const int parent = model.bodies[k].parent;
    if (parent < 0) continue;
    data.composite_W[parent] += Ic;
    work.B_W[parent] += Bc;
    data.f_W[parent] += data.f_W[k];
  }
}

}  // namespace

const ForwardDynamicsDerivatives& forward_dynamics_derivatives(const Model& model, ForwardDynamicsDerivativesData& work,
                                                               const Eigen::Ref<const Eigen::VectorXd>& q,
                                                               const Eigen::Ref<const Eigen::VectorXd>& v,
                                                               const Eigen::Ref<const Eigen::VectorXd>& tau) {
  ForwardDynamicsDerivatives& result = work.result;
  position_stage<double>(model, work.data, q);
  result.qdd = aba_at_position_stage<double>(model, work.data, v, tau);
  forward_pass(model, work);
  backward_pass(model, work);
  work.ldlt_M.compute(work.data.M);
  result.dqdd_dtau.setIdentity();
  work.ldlt_M.solveInPlace(result.dqdd_dtau);
  result.dqdd_dq.noalias() = -result.dqdd_dtau * work.dtau_dq;
  result.dqdd_dv.noalias() = -result.dqdd_dtau * work.dtau_dv;
  return result;
}

}  // namespace nnm
