#include "engine/metrics/distance_to_mode.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace nnm {
namespace {

// Squared distance from p to the segment a-b.
double squared_distance_to_segment(const Eigen::Ref<const Eigen::VectorXd>& p, const Eigen::Ref<const Eigen::VectorXd>& a,
                                   const Eigen::Ref<const Eigen::VectorXd>& b) {
  const double length_sq = (b - a).squaredNorm();
  const double s = length_sq > 0.0 ? std::clamp((p - a).dot(b - a) / length_sq, 0.0, 1.0) : 0.0;
  return (p - a - s * (b - a)).squaredNorm();
}

}  // namespace

double distance_to_polyline(const Eigen::Ref<const Eigen::VectorXd>& point,
                            const Eigen::Ref<const Eigen::MatrixXd>& vertices, bool closed) {
  const Eigen::Index m = vertices.cols();
  double best = (point - vertices.col(0)).squaredNorm();
  for (Eigen::Index j = 0; j + 1 < m; ++j)
    best = std::min(best, squared_distance_to_segment(point, vertices.col(j), vertices.col(j + 1)));
  if (closed && m > 2) best = std::min(best, squared_distance_to_segment(point, vertices.col(m - 1), vertices.col(0)));
  return std::sqrt(best);
}

double distance_to_mode_rms(const Eigen::Ref<const Eigen::MatrixXd>& q_samples,
                            const Eigen::Ref<const Eigen::MatrixXd>& orbit_vertices) {
  if (q_samples.cols() == 0) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::Index m = orbit_vertices.cols();
  double sum_sq = 0.0;
  for (Eigen::Index i = 0; i < q_samples.cols(); ++i) {
    // The nearest vertex, then the two segments at it: the nearest point of a densely sampled smooth closed curve lies
    // on one of them for samples nearer to the curve than its radius of curvature.
    Eigen::Index nearest = 0;
    (orbit_vertices.colwise() - q_samples.col(i)).colwise().squaredNorm().minCoeff(&nearest);
    const Eigen::Index before = (nearest + m - 1) % m, after = (nearest + 1) % m;
    const double d_sq = std::min(squared_distance_to_segment(q_samples.col(i), orbit_vertices.col(before),
                                                              orbit_vertices.col(nearest)),
                                 squared_distance_to_segment(q_samples.col(i), orbit_vertices.col(nearest),
                                                              orbit_vertices.col(after)));
    sum_sq += d_sq;
  }
  return std::sqrt(sum_sq / static_cast<double>(q_samples.cols()));
}

}  // namespace nnm
