#pragma once
// Derivatives of forward dynamics by forward-mode automatic differentiation.
#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "engine/dynamics/autodiff.hpp"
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

// Workspace of forward_dynamics_derivatives, sized once from a Model with dof() <= kAdMaxDirections.
struct ForwardDynamicsDerivativesData {
  explicit ForwardDynamicsDerivativesData(const Model& model);
  Data data;
  DataTpl<AdScalar> ad_data;
  AdVector q_ad, v_ad, qdd_ad;
  Eigen::MatrixXd dtau_dq, dtau_dv;
  Eigen::LDLT<Eigen::MatrixXd> ldlt_M;
  ForwardDynamicsDerivatives result;
};

// From tau = rnea(q, v, qdd(q, v, tau)): dqdd/dq = -M^-1 drnea/dq, dqdd/dv = -M^-1 drnea/dv, dqdd/dtau = M^-1
// (Carpentier and Mansard, RSS 2018), drnea/dq by forward-mode AD in n directions, drnea/dv = 2 C(q, v) exactly.
// Allocation-free.
const ForwardDynamicsDerivatives& forward_dynamics_derivatives(const Model& model, ForwardDynamicsDerivativesData& work,
                                                               const Eigen::Ref<const Eigen::VectorXd>& q,
                                                               const Eigen::Ref<const Eigen::VectorXd>& v,
                                                               const Eigen::Ref<const Eigen::VectorXd>& tau);

// The same with a workspace of its own (allocates; for one-off use).
ForwardDynamicsDerivatives forward_dynamics_derivatives(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                                                        const Eigen::Ref<const Eigen::VectorXd>& v,
                                                        const Eigen::Ref<const Eigen::VectorXd>& tau);

}  // namespace nnm
