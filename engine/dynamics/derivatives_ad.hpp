#pragma once
// Forward-dynamics derivatives by forward-mode AD of the RNEA: an independent route to forward_dynamics_derivatives,
// kept as its oracle in the tests and its baseline in the benchmark.
#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "engine/dynamics/autodiff.hpp"
#include "engine/dynamics/data.hpp"
#include "engine/dynamics/derivatives.hpp"
#include "engine/model/model.hpp"

namespace nnm {

// Workspace of forward_dynamics_derivatives_ad, sized once from a Model with dof() <= kAdMaxDirections.
struct ForwardDynamicsDerivativesAdData {
  explicit ForwardDynamicsDerivativesAdData(const Model& model);
  Data data;
  DataTpl<AdScalar> ad_data;
  AdVector q_ad, v_ad, qdd_ad;
  Eigen::MatrixXd dtau_dq, dtau_dv;
  Eigen::LDLT<Eigen::MatrixXd> ldlt_M;
  ForwardDynamicsDerivatives result;
};

// The same quantities as forward_dynamics_derivatives: drnea/dq by AD in n directions, drnea/dv = 2 C(q, v) exactly.
const ForwardDynamicsDerivatives& forward_dynamics_derivatives_ad(const Model& model,
                                                                  ForwardDynamicsDerivativesAdData& work,
                                                                  const Eigen::Ref<const Eigen::VectorXd>& q,
                                                                  const Eigen::Ref<const Eigen::VectorXd>& v,
                                                                  const Eigen::Ref<const Eigen::VectorXd>& tau);

}  // namespace nnm
