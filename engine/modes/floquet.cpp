#include "engine/modes/floquet.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>

namespace nnm {

std::vector<std::complex<double>> brake_orbit_floquet_multipliers(const Eigen::MatrixXd& half_period_flow_jacobian) {
  const Eigen::MatrixXd& A = half_period_flow_jacobian;
  const Eigen::Index n = A.rows() / 2;
  Eigen::VectorXd r = Eigen::VectorXd::Ones(2 * n);
  r.tail(n).setConstant(-1.0);
  const Eigen::MatrixXd monodromy = r.asDiagonal() * A.partialPivLu().inverse() * r.asDiagonal() * A;
  const Eigen::EigenSolver<Eigen::MatrixXd> eig(monodromy, false);
  std::vector<std::complex<double>> mu(eig.eigenvalues().begin(), eig.eigenvalues().end());
  std::sort(mu.begin(), mu.end(), [](const std::complex<double>& a, const std::complex<double>& b) {
    if (std::abs(std::abs(a) - std::abs(b)) > 1e-12) return std::abs(a) > std::abs(b);
    return std::arg(a) > std::arg(b);
  });
  return mu;
}

namespace {

// The multipliers without the trivial pair: the two closest to +1.
std::vector<std::complex<double>> nontrivial(std::vector<std::complex<double>> mu) {
  for (int trivial = 0; trivial < 2 && !mu.empty(); ++trivial)
    mu.erase(std::min_element(mu.begin(), mu.end(), [](const auto& a, const auto& b) {
      return std::abs(a - 1.0) < std::abs(b - 1.0);
    }));
  return mu;
}

}  // namespace

bool floquet_stable(const std::vector<std::complex<double>>& multipliers) {
  const std::vector<std::complex<double>> mu = nontrivial(multipliers);
  return std::all_of(mu.begin(), mu.end(), [](const auto& m) { return std::abs(m) <= 1.0 + 1e-6; });
}

double floquet_branch_test(const std::vector<std::complex<double>>& multipliers) {
  std::complex<double> product = 1.0;
  for (const std::complex<double>& m : nontrivial(multipliers)) product *= m - 1.0;
  return product.real();
}

}  // namespace nnm
