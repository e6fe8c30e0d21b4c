// The analytical forward-dynamics derivatives and the shared position stage against independent routes: the AD
// derivatives (forward_dynamics_derivatives_ad), second-order central differences of the ABA, the Coriolis identity
// drnea/dv = 2C, and the ABA against M^-1 (tau - h) from CRBA and RNEA.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>

#include "engine/dynamics/dynamics.hpp"
#include "engine/model/urdf_loader.hpp"
#include "support/dynamics_case_test.hpp"
#include "support/dynamics_cases.hpp"
#include "support/test_constants.hpp"

namespace nnm {
namespace {

using test::random_configuration;
using test::random_vector;
using test::relative_error;

constexpr int kCheckedStates = 12;
using test::kEps;

double condition_number(const Eigen::MatrixXd& M) {
  const Eigen::VectorXd eigenvalues = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues();
  return eigenvalues.maxCoeff() / eigenvalues.minCoeff();
}

class AnalyticDerivatives : public test::DynamicsCaseTest {
 protected:
  AnalyticDerivatives() : DynamicsCaseTest(7) {}
};

// Analytical and AD derivatives are exact; they differ by rounding in drnea (sums of O(1) terms, ~1e-15 relative),
// which the shared M^-1 amplifies by at most cond(M): 1e-15 cond(M) with cond(M) asserted < 1e5.
TEST_P(AnalyticDerivatives, MatchAdDerivatives) {
  const int n = model_.dof();
  Data data(model_);
  ForwardDynamicsDerivativesData work(model_);
  ForwardDynamicsDerivativesAdData ad_work(model_);
  for (int k = 0; k < kCheckedStates; ++k) {
    const Eigen::VectorXd q = random_configuration(model_, rng_);
    const Eigen::VectorXd v = random_vector(n, 2.0, rng_);
    const Eigen::VectorXd tau = random_vector(n, 20.0, rng_);
    const double tolerance = 1e-15 * condition_number(crba(model_, data, q));
    ASSERT_LT(tolerance, 1e-10);
    const ForwardDynamicsDerivatives& d = forward_dynamics_derivatives(model_, work, q, v, tau);
    const ForwardDynamicsDerivatives& d_ad = forward_dynamics_derivatives_ad(model_, ad_work, q, v, tau);
    EXPECT_LT(relative_error(d.qdd, d_ad.qdd), tolerance) << "q = " << q.transpose();
    EXPECT_LT(relative_error(d.dqdd_dq, d_ad.dqdd_dq), tolerance) << "q = " << q.transpose();
    EXPECT_LT(relative_error(d.dqdd_dv, d_ad.dqdd_dv), tolerance) << "q = " << q.transpose();
    EXPECT_LT(relative_error(d.dqdd_dtau, d_ad.dqdd_dtau), tolerance) << "q = " << q.transpose();
  }
}

// Second-order central differences of the ABA at h = 1e-6. Truncation h^2 |qdd'''| / 6 is ~1e-12 of the O(1)
// derivatives at these states (1e-9 allowed); rounding: each ABA solves M qdd = tau - h to about
// 16 eps |M^-1| (|tau| + |h| + |M| |qdd|) (the forward error of a backward-stable solve), which the difference quotient
// divides by the step, in each of n columns, relative to the Jacobian's norm. A wrong term is off by O(1e-2) or more.
TEST_P(AnalyticDerivatives, MatchCentralDifferences) {
  const int n = model_.dof();
  Data data(model_);
  ForwardDynamicsDerivativesData work(model_);
  const double h = 1e-6;
  for (int k = 0; k < kCheckedStates; ++k) {
    const Eigen::VectorXd q = random_configuration(model_, rng_);
    const Eigen::VectorXd v = random_vector(n, 2.0, rng_);
    const Eigen::VectorXd tau = rnea(model_, data, q, v, random_vector(n, 5.0, rng_));
    const ForwardDynamicsDerivatives& d = forward_dynamics_derivatives(model_, work, q, v, tau);
    const Eigen::MatrixXd M = crba(model_, data, q);
    const double rhs_scale = tau.norm() + nonlinear_effects(model_, data, q, v).norm() + M.norm() * d.qdd.norm();
    const double rounding = 16 * std::sqrt(n) * kEps * d.dqdd_dtau.norm() * rhs_scale / h;
    const auto tolerance = [rounding](const Eigen::MatrixXd& J) { return 1e-9 + rounding / J.norm(); };
    Eigen::MatrixXd fd[3] = {Eigen::MatrixXd(n, n), Eigen::MatrixXd(n, n), Eigen::MatrixXd(n, n)};
    for (int input = 0; input < 3; ++input)
      for (int j = 0; j < n; ++j) {
        Eigen::VectorXd plus[3] = {q, v, tau}, minus[3] = {q, v, tau};
        plus[input](j) += h;
        minus[input](j) -= h;
        const Eigen::VectorXd qdd_plus = aba(model_, data, plus[0], plus[1], plus[2]);
        // The step actually taken: x + h rounds by eps |x|, 4e-9 of h at |tau| = 20.
        const double step = plus[input](j) - minus[input](j);
        fd[input].col(j) = (qdd_plus - aba(model_, data, minus[0], minus[1], minus[2])) / step;
      }
    EXPECT_LT(relative_error(d.dqdd_dq, fd[0]), tolerance(fd[0])) << "q = " << q.transpose();
    EXPECT_LT(relative_error(d.dqdd_dv, fd[1]), tolerance(fd[1])) << "q = " << q.transpose();
    EXPECT_LT(relative_error(d.dqdd_dtau, fd[2]), tolerance(fd[2])) << "q = " << q.transpose();
  }
}

// The analytical drnea/dv is 2 C(q, v) of the Christoffel-consistent factorisation, and the M of the same backward
// pass is the CRBA's: both are sums of the same O(1) products in another order, 1e-13 relative.
TEST_P(AnalyticDerivatives, VelocityJacobianIsTwiceCoriolisAndMassMatrixIsCrba) {
  const int n = model_.dof();
  Data data(model_);
  ForwardDynamicsDerivativesData work(model_);
  for (int k = 0; k < kCheckedStates; ++k) {
    const Eigen::VectorXd q = random_configuration(model_, rng_);
    const Eigen::VectorXd v = random_vector(n, 2.0, rng_);
    const Eigen::VectorXd tau = random_vector(n, 20.0, rng_);
    forward_dynamics_derivatives(model_, work, q, v, tau);
    EXPECT_LT(relative_error(work.dtau_dv, 2.0 * coriolis_matrix(model_, data, q, v)), 1e-13) << "q = " << q.transpose();
    EXPECT_LT(relative_error(work.data.M, crba(model_, data, q)), 1e-13) << "q = " << q.transpose();
  }
}

// ABA (through the shared position stage) against the independent route M^-1 (tau - h) from CRBA and RNEA by LDLT.
// Both are backward stable: the difference is bounded by n cond(M) eps times a small constant (16), below 2e-13 on
// the David-like arm (cond(M) ~1e2) and up to 7e-11 on the iiwa (cond(M) up to ~6e3) at these states.
TEST_P(AnalyticDerivatives, AbaMatchesCrbaAndRnea) {
  const int n = model_.dof();
  Data data(model_);
  for (int k = 0; k < kCheckedStates; ++k) {
    const Eigen::VectorXd q = random_configuration(model_, rng_);
    const Eigen::VectorXd v = random_vector(n, 2.0, rng_);
    const Eigen::VectorXd tau = random_vector(n, 20.0, rng_);
    const Eigen::MatrixXd M = crba(model_, data, q);
    const double tolerance = 16 * n * condition_number(M) * kEps;
    const Eigen::VectorXd qdd_reference = M.ldlt().solve(tau - nonlinear_effects(model_, data, q, v));
    EXPECT_LT(relative_error(aba(model_, data, q, v, tau), qdd_reference), tolerance) << "q = " << q.transpose();
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, AnalyticDerivatives, testing::Values("tree", "iiwa14", "david_arm", "david_arm_hammer"));

}  // namespace
}  // namespace nnm
