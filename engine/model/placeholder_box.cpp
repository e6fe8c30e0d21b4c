#include "engine/model/placeholder_box.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace nnm {

void set_placeholder_box(Visual& visual, const BodyInertia& inertia_L, const Eigen::Isometry3d& X_BL) {
  if (!(inertia_L.mass_kg > 0.0)) {
    visual.X_BPlaceholder = visual.X_BV;
    visual.placeholder_size_m = Eigen::Vector3d::Constant(kMasslessSide_m);
    return;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> principal(inertia_L.I_Bcm_B);
  Eigen::Matrix3d R_LP = principal.eigenvectors();
  if (R_LP.determinant() < 0.0) R_LP.col(2) = -R_LP.col(2);  // a rotation, not a reflection
  const Eigen::Vector3d I_P = principal.eigenvalues();
  // A uniform box of sides (x, y, z) has I_x = m (y^2 + z^2) / 12, so x^2 = 6 (I_y + I_z - I_x) / m.
  for (int axis = 0; axis < 3; ++axis) {
    const double sum_of_others = I_P.sum() - I_P[axis];
    visual.placeholder_size_m[axis] = std::sqrt(std::max(0.0, 6.0 * (sum_of_others - I_P[axis]) / inertia_L.mass_kg));
  }
  Eigen::Isometry3d X_LP = Eigen::Isometry3d::Identity();
  X_LP.linear() = R_LP;
  X_LP.translation() = inertia_L.p_BoBcm_B;
  visual.X_BPlaceholder = X_BL * X_LP;
}

}  // namespace nnm
