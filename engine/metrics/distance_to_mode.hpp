#pragma once
// Distance to the mode ||q_e|| (physics.md 5): phase-free, from each sample to the nearest point of the target orbit.
#include <Eigen/Core>

namespace nnm {

// Euclidean distance in joint space from point to the polyline through the columns of vertices (n x M, M >= 1);
// closed: the last vertex joins the first.
double distance_to_polyline(const Eigen::Ref<const Eigen::VectorXd>& point,
                            const Eigen::Ref<const Eigen::MatrixXd>& vertices, bool closed);

// RMS over the columns of q_samples (n x N) of their distance to the closed orbit through orbit_vertices (n x M,
// dense along a smooth curve): per sample the nearer of the two segments at its nearest vertex; NaN without samples. The study's (4.12) pairs samples with the mode in an unstated way; nearest points do not
// depend on the phase.
double distance_to_mode_rms(const Eigen::Ref<const Eigen::MatrixXd>& q_samples,
                            const Eigen::Ref<const Eigen::MatrixXd>& orbit_vertices);

}  // namespace nnm
