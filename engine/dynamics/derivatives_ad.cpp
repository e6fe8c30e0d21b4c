#include "engine/dynamics/derivatives_ad.hpp"

#include <string>

#include "engine/common/errors.hpp"
#include "engine/dynamics/aba.hpp"
#include "engine/dynamics/coriolis.hpp"
#include "engine/dynamics/crba.hpp"
#include "engine/dynamics/rnea.hpp"

namespace nnm {

namespace {

const Model& checked_for_ad(const Model& model) {
  if (model.dof() > kAdMaxDirections)
    throw InputError("model", "forward_dynamics_derivatives_ad supports at most " +
                                  std::to_string(kAdMaxDirections) + " joints, the model has " +
                                  std::to_string(model.dof()));
  return model;
}

}  // namespace

ForwardDynamicsDerivativesAdData::ForwardDynamicsDerivativesAdData(const Model& model)
    : data(checked_for_ad(model)),
      ad_data(model),
      q_ad(model.dof()),
      v_ad(model.dof()),
      qdd_ad(model.dof()),
      dtau_dq(model.dof(), model.dof()),
      dtau_dv(model.dof(), model.dof()),
      ldlt_M(model.dof()),
      result{Eigen::VectorXd::Zero(model.dof()), Eigen::MatrixXd::Zero(model.dof(), model.dof()),
             Eigen::MatrixXd::Zero(model.dof(), model.dof()), Eigen::MatrixXd::Zero(model.dof(), model.dof())} {}

const ForwardDynamicsDerivatives& forward_dynamics_derivatives_ad(const Model& model,
                                                                  ForwardDynamicsDerivativesAdData& work,
                                                                  const Eigen::Ref<const Eigen::VectorXd>& q,
                                                                  const Eigen::Ref<const Eigen::VectorXd>& v,
                                                                  const Eigen::Ref<const Eigen::VectorXd>& tau) {
  const int n = model.dof();
  ForwardDynamicsDerivatives& result = work.result;
  result.qdd = aba<double>(model, work.data, q, v, tau);
  work.ldlt_M.compute(crba<double>(model, work.data, q));
  result.dqdd_dtau.setIdentity();
  work.ldlt_M.solveInPlace(result.dqdd_dtau);

  seed_ad_vector(q, n, 0, work.q_ad);
  for (int i = 0; i < n; ++i) {
    work.v_ad(i) = AdScalar(v(i), AdDerivatives::Zero(n));
    work.qdd_ad(i) = AdScalar(result.qdd(i), AdDerivatives::Zero(n));
  }
  const AdVector& tau_ad = rnea<AdScalar>(model, work.ad_data, work.q_ad, work.v_ad, work.qdd_ad);
  for (int i = 0; i < n; ++i) work.dtau_dq.row(i) = tau_ad(i).derivatives().transpose();
  // tau depends on v only through C(q, v) v, and d(C v)/dv = 2C for the Christoffel-consistent C.
  work.dtau_dv = 2.0 * coriolis_matrix<double>(model, work.data, q, v);
  result.dqdd_dq.noalias() = -result.dqdd_dtau * work.dtau_dq;
  result.dqdd_dv.noalias() = -result.dqdd_dtau * work.dtau_dv;
  return result;
}

}  // namespace nnm
