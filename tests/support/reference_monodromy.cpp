#include "support/reference_monodromy.hpp"

#include <algorithm>
#include <limits>
#include <numbers>

#include "engine/modes/dormand_prince_853.hpp"
#include "engine/modes/floquet.hpp"

namespace nnm::test {

Eigen::MatrixXd dop853_monodromy(ConservativeSystem& system, const Eigen::VectorXd& q_ref, const Eigen::VectorXd& q0,
                                 double tau_s, double sensitivity_tol, long& steps) {
  const int n = system.dof();
  Eigen::VectorXd q(n), qdd(n);
  Eigen::MatrixXd dq(n, n), dv(n, n);
  const auto rhs = [&](const Eigen::MatrixXd& Y, Eigen::MatrixXd& dY) {
    q = q_ref + Y.col(0).head(n);
    system.acceleration_derivatives(q, Y.col(0).tail(n), qdd, dq, dv);
    dY.col(0) << Y.col(0).tail(n), qdd;
    dY.rightCols(2 * n).topRows(n) = Y.rightCols(2 * n).bottomRows(n);
    dY.rightCols(2 * n).bottomRows(n) = dq * Y.rightCols(2 * n).topRows(n) + dv * Y.rightCols(2 * n).bottomRows(n);
  };
  const auto state_rhs = [&](const Eigen::VectorXd& y, Eigen::VectorXd& dy) {
    q = q_ref + y.head(n);
    dy << y.tail(n), system.acceleration(q, y.tail(n));
  };
  DormandPrince853 integrator(2 * n, 1 + 2 * n, rhs, state_rhs);
  DormandPrinceTolerances tolerances;
  const double amplitude = (q0 - q_ref).lpNorm<Eigen::Infinity>();
  tolerances.atol.resize(2 * n);
  tolerances.atol << Eigen::VectorXd::Constant(n, 1e-12 * amplitude),
      Eigen::VectorXd::Constant(n, 1e-12 * amplitude * std::numbers::pi / tau_s);
  tolerances.sensitivity_tol = sensitivity_tol;
  Eigen::MatrixXd Y0 = Eigen::MatrixXd::Zero(2 * n, 1 + 2 * n), outputs;
  Y0.col(0).head(n) = q0 - q_ref;
  Y0.rightCols(2 * n).setIdentity();
  integrator.integrate(Y0, tau_s, tolerances, Eigen::VectorXd(), outputs);
  steps = integrator.steps();
  return integrator.state().rightCols(2 * n);
}

std::vector<std::complex<double>> nontrivial_multipliers(const Eigen::MatrixXd& monodromy) {
  std::vector<std::complex<double>> mu = brake_orbit_floquet_multipliers(monodromy);
  for (int k = 0; k < 2; ++k)
    mu.erase(std::min_element(mu.begin(), mu.end(),
                              [](auto a, auto b) { return std::abs(a - 1.0) < std::abs(b - 1.0); }));
  return mu;
}

double multiplier_deviation(const std::vector<std::complex<double>>& mu,
                            const std::vector<std::complex<double>>& reference) {
  double deviation = 0.0;
  for (const std::complex<double>& m : mu) {
    double nearest = std::numeric_limits<double>::infinity();
    for (const std::complex<double>& r : reference) nearest = std::min(nearest, std::abs(m - r));
    deviation = std::max(deviation, nearest);
  }
  return deviation;
}

}  // namespace nnm::test
