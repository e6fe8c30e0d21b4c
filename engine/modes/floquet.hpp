#pragma once
// Floquet multipliers of brake orbits (physics.md 2, stability): the monodromy from the half-period flow Jacobian, the
// stability test and the branch-point test function.
#include <Eigen/Core>
#include <complex>
#include <vector>

namespace nnm {

// The 2n Floquet multipliers of a brake orbit from its half-period flow Jacobian A: by time reversibility
// (R = diag(I, -I)) the monodromy is Phi(T) = R A^-1 R A. Sorted by decreasing modulus, then angle.
std::vector<std::complex<double>> brake_orbit_floquet_multipliers(const Eigen::MatrixXd& half_period_flow_jacobian);

// Linear stability (physics.md 2): every |mu| <= 1 + 1e-6 apart from the two multipliers closest to +1.
bool floquet_stable(const std::vector<std::complex<double>>& multipliers);

// Re prod (mu - 1) over the multipliers but the trivial pair: a pair on the unit circle adds |mu - 1|^2 > 0, a positive
// real pair (mu, 1/mu) -(mu - 1)^2 / mu < 0, so the sign changes where a pair passes through +1 (a branch point).
double floquet_branch_test(const std::vector<std::complex<double>>& multipliers);

}  // namespace nnm
