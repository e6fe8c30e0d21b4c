#include "engine/modes/linear_modes.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>

#include "engine/common/errors.hpp"

namespace nnm {

std::vector<LinearMode> linear_modes(ConservativeSystem& system, const Eigen::VectorXd& q_eq) {
  const Eigen::MatrixXd K = system.potential_hessian(q_eq);
  const Eigen::MatrixXd M0 = system.mass_matrix(q_eq);
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(K, M0);  // ascending, V^T M0 V = I
  if (eig.info() != Eigen::Success) throw InputError("q_eq_deg", "the generalized eigenproblem K v = w^2 M v failed");
  std::vector<LinearMode> modes;
  for (int k = 0; k < system.dof(); ++k) {
    const double omega2 = eig.eigenvalues()(k);
    if (!(omega2 > 0.0)) throw InputError("q_eq_deg", "the equilibrium is not a strict minimum (omega^2 <= 0)");
    LinearMode mode;
    mode.index = k + 1;
    mode.omega_rad_s = std::sqrt(omega2);
    mode.frequency_hz = mode.omega_rad_s / (2.0 * std::numbers::pi);
    mode.shape = eig.eigenvectors().col(k);
    mode.shape.cwiseAbs().maxCoeff(&mode.dominant_joint);
    if (mode.shape(mode.dominant_joint) < 0.0) mode.shape = -mode.shape;
    modes.push_back(std::move(mode));
  }
  return modes;
}

}  // namespace nnm
