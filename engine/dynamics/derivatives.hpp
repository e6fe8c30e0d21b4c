#pragma once
// Analytical derivatives of forward dynamics (Carpentier and Mansard, RSS 2018), in ground coordinates.
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "engine/dynamics/data.hpp"
#include "engine/model/model.hpp"

namespace nnm {

// qdd = aba(q, v, tau) and its partial derivatives, each n x n.
struct ForwardDynamicsDerivatives {
  Eigen::VectorXd qdd;
  Eigen::MatrixXd dqdd_dq;
  Eigen::MatrixXd dqdd_dv;
  Eigen::MatrixXd dqdd_dtau;  // = M(q)^-1
};

// Workspace of forward_dynamics_derivatives, sized once from a Model.
struct ForwardDynamicsDerivativesData {
  explicit ForwardDynamicsDerivativesData(const Model& model);
  Data data;  // position stage, aba, then composite inertias (composite_W), forces (f_W) and M
  // Per joint j, the parts of d v / d q_j, d a / d q_j and d a / d qd_j shared by its whole subtree (Pinocchio's
  // dVdq, dAdq, dAdv), world axes.
  std::vector<SpatialVector<double>> dv_dq_W;  // v_parent x S_j
  std::vector<SpatialVector<double>> da_dq_W;  // a_parent x S_j + v_parent x (v_parent x S_j)
  std::vector<SpatialVector<double>> da_dv_W;  // (v_j + v_parent) x S_j
  // B = (v x*) I - I (v x) + (I v) x-bar of each body (d f / d v at the subtree's motion), then composite.
  std::vector<SpatialMatrix<double>> B_W;
  std::vector<SpatialVector<double>> IS_W, BtS_W;     // composite I S and B^T S of each joint
  std::vector<SpatialVector<double>> dF_dq_W, dF_dv_W; // the subtree's force change per unit q_j, qd_j
  Eigen::MatrixXd dtau_dq, dtau_dv;                    // of tau = rnea(q, v, qdd)
  Eigen::LDLT<Eigen::MatrixXd> ldlt_M;
  ForwardDynamicsDerivatives result;
};

// From tau = rnea(q, v, qdd(q, v, tau)): dqdd/dq = -M^-1 drnea/dq, dqdd/dv = -M^-1 drnea/dv, dqdd/dtau = M^-1, with
// drnea/dq, drnea/dv and M from one backward pass over the motion ABA leaves; the position stage is computed once.
// Allocation-free.
const ForwardDynamicsDerivatives& forward_dynamics_derivatives(const Model& model, ForwardDynamicsDerivativesData& work,
                                                               const Eigen::Ref<const Eigen::VectorXd>& q,
                                                               const Eigen::Ref<const Eigen::VectorXd>& v,
                                                               const Eigen::Ref<const Eigen::VectorXd>& tau);

}  // namespace nnm
