// engine/dynamics with the AdScalar: derivatives of forward dynamics against central differences and against AD
// straight through the ABA, and the energy identities (g = dV_g/dq, dE/dt = v^T tau, dM/dt = C + C^T) taken exactly.
#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <utility>

#include <Eigen/Eigenvalues>

#include "engine/dynamics/dynamics.hpp"
#include "engine/model/urdf_loader.hpp"
#include "support/dynamics_case_test.hpp"
#include "support/dynamics_cases.hpp"

namespace nnm {
namespace {

using test::random_configuration;
using test::random_vector;
using test::relative_error;

constexpr int kAdCheckedStates = 20;

// AD values as doubles; each AdScalar's derivative vector as a row.
Eigen::VectorXd values(const AdVector& x) {
  Eigen::VectorXd out(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) out(i) = x(i).value();
  return out;
}
Eigen::MatrixXd jacobian(const AdVector& x, int num_directions) {
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(x.size(), num_directions);
  for (Eigen::Index i = 0; i < x.size(); ++i)
    if (x(i).derivatives().size() > 0) out.row(i) = x(i).derivatives().transpose();
  return out;
}

// x as AdScalars moving along direction dx (one derivative direction).
AdVector along(const Eigen::VectorXd& x, const Eigen::VectorXd& dx) {
  AdVector out(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) out(i) = AdScalar(x(i), AdDerivatives::Constant(1, dx(i)));
  return out;
}

class AdDynamics : public test::DynamicsCaseTest {
 protected:
  AdDynamics() : DynamicsCaseTest(42) {}
};

// Fourth-order central differences of the ABA, step h = 1e-3 (rad, rad/s, N m), at realistic states (tau = rnea at
// |a| <= 5 rad/s^2). Error model: truncation h^4 |f^(5)| / 30, rounding cond(M) eps |qdd| / h; with cond(M) < 1e4 and
// |qdd| ~ 10 the rounding is ~2e-8 absolute against Jacobian norms >= 50 (< 1e-9 relative) and the truncation, seen
// as the 1e-6 error of the second-order stencil shrinking as h^2, is below 1e-10. Tolerance 1e-8; a wrong derivative
// term is off by O(1).
TEST_P(AdDynamics, ForwardDynamicsDerivativesMatchCentralDifferences) {
  const int n = model_.dof();
  Data data(model_);
  ForwardDynamicsDerivativesData work(model_);
  const double h = 1e-3;
  for (int k = 0; k < kAdCheckedStates; ++k) {
    const Eigen::VectorXd q = random_configuration(model_, rng_);
    const Eigen::VectorXd v = random_vector(n, 2.0, rng_);
    const Eigen::VectorXd tau = rnea(model_, data, q, v, random_vector(n, 5.0, rng_));
    const ForwardDynamicsDerivatives& d = forward_dynamics_derivatives(model_, work, q, v, tau);
    EXPECT_LT(relative_error(d.qdd, aba(model_, data, q, v, tau)), 1e-14);
    // aba returns a reference into data: each evaluation is copied before the next.
    auto derivative = [&](int input, int j) {
      Eigen::VectorXd stencil = Eigen::VectorXd::Zero(n);
      for (const auto& [steps, weight] : {std::pair{1, 8.0}, {-1, -8.0}, {2, -1.0}, {-2, 1.0}}) {
        Eigen::VectorXd x[3] = {q, v, tau};
        x[input](j) += steps * h;
        stencil += weight * aba(model_, data, x[0], x[1], x[2]);
      }
      return Eigen::VectorXd(stencil / (12 * h));
    };
    Eigen::MatrixXd fd_q(n, n), fd_v(n, n), fd_tau(n, n);
    for (int j = 0; j < n; ++j) {
      fd_q.col(j) = derivative(0, j);
      fd_v.col(j) = derivative(1, j);
      fd_tau.col(j) = derivative(2, j);
    }
    EXPECT_LT(relative_error(d.dqdd_dq, fd_q), 1e-8) << "q = " << q.transpose();
    EXPECT_LT(relative_error(d.dqdd_dv, fd_v), 1e-8) << "q = " << q.transpose();
    EXPECT_LT(relative_error(d.dqdd_dtau, fd_tau), 1e-8) << "q = " << q.transpose();
  }
}

// Two exact routes to the same derivatives: the analytical RNEA derivatives (forward_dynamics_derivatives) and AD
// through the ABA in 3n directions. Both are exact up to rounding amplified by cond(M) < 1e5: 1e-10.
TEST_P(AdDynamics, ForwardDynamicsDerivativesMatchAdThroughAba) {
  const int n = model_.dof();
  DataTpl<AdScalar> ad_data(model_);
  ForwardDynamicsDerivativesData work(model_);
  AdVector q_ad, v_ad, tau_ad;
  for (int k = 0; k < kAdCheckedStates; ++k) {
    const Eigen::VectorXd q = random_configuration(model_, rng_);
    const Eigen::VectorXd v = random_vector(n, 2.0, rng_);
    const Eigen::VectorXd tau = random_vector(n, 20.0, rng_);
    seed_ad_vector(q, 3 * n, 0, q_ad);
    seed_ad_vector(v, 3 * n, n, v_ad);
    seed_ad_vector(tau, 3 * n, 2 * n, tau_ad);
    const Eigen::MatrixXd J = jacobian(aba(model_, ad_data, q_ad, v_ad, tau_ad), 3 * n);
    const ForwardDynamicsDerivatives& d = forward_dynamics_derivatives(model_, work, q, v, tau);
    EXPECT_LT(relative_error(d.dqdd_dq, J.leftCols(n)), 1e-10);
    EXPECT_LT(relative_error(d.dqdd_dv, J.middleCols(n, n)), 1e-10);
    EXPECT_LT(relative_error(d.dqdd_dtau, J.rightCols(n)), 1e-10);
  }
}

// g = dV_g/dq (the sign convention of physics.md 1), by AD of the potential: same sums, 1e-12.
TEST_P(AdDynamics, GravityTorqueIsGradientOfPotential) {
  const int n = model_.dof();
  Data data(model_);
  DataTpl<AdScalar> ad_data(model_);
  AdVector q_ad;
  for (int k = 0; k < kAdCheckedStates; ++k) {
    const Eigen::VectorXd q = random_configuration(model_, rng_);
    seed_ad_vector(q, n, 0, q_ad);
    const AdScalar V = gravity_potential_energy(model_, ad_data, q_ad);
    EXPECT_NEAR(V.value(), gravity_potential_energy(model_, data, q), 1e-14);
    const Eigen::VectorXd g = gravity_torque(model_, data, q);
    EXPECT_LT(relative_error(V.derivatives(), g), 1e-12) << "q = " << q.transpose();
  }
}

// Power balance along the exact forward dynamics: d/dt (T + V_g) at (q, v, qdd = aba(q, v, tau)) equals v^T tau.
// The time derivative is exact (AD along (v, qdd)); the terms cancel from magnitude |v| (|tau| + |h|), so the bound is
// 1e-12 of that scale. A Coriolis, gravity or energy error breaks it at O(1).
TEST_P(AdDynamics, EnergyRateEqualsJointPower) {
  const int n = model_.dof();
  Data data(model_);
  DataTpl<AdScalar> ad_data(model_);
  for (int k = 0; k < kAdCheckedStates; ++k) {
    const Eigen::VectorXd q = random_configuration(model_, rng_);
    const Eigen::VectorXd v = random_vector(n, 2.0, rng_);
    const Eigen::VectorXd tau = k % 2 == 0 ? random_vector(n, 20.0, rng_) : Eigen::VectorXd::Zero(n);
    const Eigen::VectorXd qdd = aba(model_, data, q, v, tau);
    const AdVector q_t = along(q, v), v_t = along(v, qdd);
    const AdScalar energy = kinetic_energy(model_, ad_data, q_t, v_t) + gravity_potential_energy(model_, ad_data, q_t);
    const double scale = v.norm() * (tau.norm() + nonlinear_effects(model_, data, q, v).norm());
    EXPECT_NEAR(energy.derivatives()(0), v.dot(tau), 1e-12 * scale) << "q = " << q.transpose();
  }
}

// dM/dt = C + C^T (so dM/dt - 2C is skew), with dM/dt exact by AD of the CRBA along v: 1e-12 relative.
TEST_P(AdDynamics, MassMatrixRateIsCoriolisPlusTranspose) {
  const int n = model_.dof();
  Data data(model_);
  DataTpl<AdScalar> ad_data(model_);
  for (int k = 0; k < kAdCheckedStates; ++k) {
    const Eigen::VectorXd q = random_configuration(model_, rng_);
    const Eigen::VectorXd v = random_vector(n, 2.0, rng_);
    const Eigen::MatrixX<AdScalar>& M_t = crba(model_, ad_data, along(q, v));
    Eigen::MatrixXd M_dot(n, n);
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c) M_dot(r, c) = M_t(r, c).derivatives().size() > 0 ? M_t(r, c).derivatives()(0) : 0.0;
    const Eigen::MatrixXd C = coriolis_matrix(model_, data, q, v);
    EXPECT_LT(relative_error(C + C.transpose(), M_dot), 1e-12) << "q = " << q.transpose();
  }
}

// C is the Christoffel-consistent factorisation (C_ij = sum_k Gamma_ijk v_k, Gamma symmetric in j, k), hence
// dh/dv = 2C, which forward_dynamics_derivatives_ad relies on; dh/dv exact by AD of the RNEA: 1e-12 relative.
TEST_P(AdDynamics, NonlinearEffectsVelocityJacobianIsTwiceCoriolis) {
  const int n = model_.dof();
  Data data(model_);
  DataTpl<AdScalar> ad_data(model_);
  AdVector q_ad(n), v_ad;
  for (int k = 0; k < kAdCheckedStates; ++k) {
    const Eigen::VectorXd q = random_configuration(model_, rng_);
    const Eigen::VectorXd v = random_vector(n, 2.0, rng_);
    for (int i = 0; i < n; ++i) q_ad(i) = AdScalar(q(i), AdDerivatives::Zero(n));
    seed_ad_vector(v, n, 0, v_ad);
    const Eigen::MatrixXd dh_dv = jacobian(nonlinear_effects(model_, ad_data, q_ad, v_ad), n);
    EXPECT_LT(relative_error(2.0 * coriolis_matrix(model_, data, q, v), dh_dv), 1e-12) << "q = " << q.transpose();
  }
}

// AD and double instantiations compute the same values by the same template; only the operation order differs
// (Eigen vectorises double). RNEA and the Jacobian sum O(1) terms: 1e-14. The ABA solves with M: 10 cond(M) eps.
TEST_P(AdDynamics, AdValuesEqualDoubleValues) {
  const int n = model_.dof();
  Data data(model_);
  DataTpl<AdScalar> ad_data(model_);
  AdVector q_ad, v_ad, a_ad;
  const Eigen::VectorXd q = random_configuration(model_, rng_);
  const Eigen::VectorXd v = random_vector(n, 2.0, rng_);
  const Eigen::VectorXd a = random_vector(n, 5.0, rng_);
  seed_ad_vector(q, 3 * n, 0, q_ad);
  seed_ad_vector(v, 3 * n, n, v_ad);
  seed_ad_vector(a, 3 * n, 2 * n, a_ad);
  const Eigen::VectorXd M_eigenvalues = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(crba(model_, data, q)).eigenvalues();
  const double cond_M = M_eigenvalues.maxCoeff() / M_eigenvalues.minCoeff();
  EXPECT_LT(relative_error(values(rnea(model_, ad_data, q_ad, v_ad, a_ad)), rnea(model_, data, q, v, a)), 1e-14);
  EXPECT_LT(relative_error(values(aba(model_, ad_data, q_ad, v_ad, a_ad)), aba(model_, data, q, v, a)),
            10 * cond_M * std::numeric_limits<double>::epsilon());
  const int frame = static_cast<int>(model_.frames.size()) - 1;
  const Eigen::Matrix<AdScalar, 6, Eigen::Dynamic>& J_ad = frame_jacobian(model_, ad_data, q_ad, frame);
  Eigen::MatrixXd J_values(6, n);
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < n; ++c) J_values(r, c) = J_ad(r, c).value();
  EXPECT_LT(relative_error(J_values, frame_jacobian(model_, data, q, frame)), 1e-14);
}

INSTANTIATE_TEST_SUITE_P(Robots, AdDynamics, testing::Values("tree", "slider_arm", "iiwa14", "david_arm", "david_arm_hammer"));

}  // namespace
}  // namespace nnm
