#pragma once
// Branch switching at a simple branch point of brake orbits: the direction of the bifurcating branch.
#include <Eigen/Core>

namespace nnm {

// At a simple branch point the n x (n + 1) Jacobian J of the brake-orbit residual has a two-dimensional null space,
// spanned by the tangent t of the branch followed and the direction of the other. Returns the unit vector of J's
// near-null space (its two smallest right singular vectors) orthogonal to t: the perpendicular switch, which meets the
// other branch on the hyperplane it defines for a symmetry-breaking (pitchfork) and a transcritical branch point alike.
// Throws std::invalid_argument unless J is n x (n + 1) and t has n + 1 entries.
Eigen::VectorXd bifurcating_direction(const Eigen::MatrixXd& jacobian, const Eigen::VectorXd& tangent);

}  // namespace nnm
