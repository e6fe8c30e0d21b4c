#pragma once
// The box a visual is drawn as when its mesh is missing (as MuJoCo and Meshcat draw a link from its inertia).
#include <Eigen/Geometry>

#include "engine/model/model.hpp"

namespace nnm {

// Sets visual.X_BPlaceholder and placeholder_size_m from the link's mass properties inertia_L (in link frame L, placed
// in the body at X_BL): the uniform box with that mass and those principal moments, along the principal axes, at the
// centre of mass; a kMasslessSide_m cube at the visual's origin when the link has no mass.
void set_placeholder_box(Visual& visual, const BodyInertia& inertia_L, const Eigen::Isometry3d& X_BL);

inline constexpr double kMasslessSide_m = 0.05;

}  // namespace nnm
