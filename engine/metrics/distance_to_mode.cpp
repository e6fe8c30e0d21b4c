#include "engine/metrics/distance_to_mode.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace nnm {
namespace {

// Squared distance from p to the segment a-b.
double squared_distance_to_segment(const Eigen::Ref<const Eigen::VectorXd>& p, const Eigen::Ref<const Eigen::VectorXd>& a,
                                   const Eigen::Ref<const Eigen::VectorXd>& b) {
  const double length_sq = (b - a).squaredNorm();
  const double s = length_sq > 0.0 ? std::clamp((p - a).dot(b - a) / length_sq, 0.0, 1.0) : 0.0;
  return (p - a - s * (b - a)).squaredNorm();
}

// The orbit's vertices sorted along the coordinate they spread most in: only those within the best distance so far
// of a sample in that coordinate can be nearer, a small window of a dense curve.
class VertexIndex {
 public:
  explicit VertexIndex(const Eigen::Ref<const Eigen::MatrixXd>& vertices) : vertices_(vertices), order_(vertices.cols()) {
    const Eigen::VectorXd spread = vertices.rowwise().maxCoeff() - vertices.rowwise().minCoeff();
    spread.maxCoeff(&axis_);
    for (Eigen::Index j = 0; j < vertices.cols(); ++j) order_[j] = j;
    std::sort(order_.begin(), order_.end(),
              [&](Eigen::Index a, Eigen::Index b) { return vertices(axis_, a) < vertices(axis_, b); });
    sorted_.resize(order_.size());
    for (std::size_t r = 0; r < order_.size(); ++r) sorted_[r] = vertices(axis_, order_[r]);
  }

  // The first column nearest to p (the lowest index among equally near ones); guess: a column likely near.
  Eigen::Index nearest(const Eigen::Ref<const Eigen::VectorXd>& p, Eigen::Index guess) const {
    Eigen::Index best = guess;
    double best_sq = (vertices_.col(guess) - p).squaredNorm();
    const double x = p(axis_);
    // Outward from x in the sorted order, on each side until the axis gap alone exceeds the best distance.
    const std::size_t start = static_cast<std::size_t>(std::lower_bound(sorted_.begin(), sorted_.end(), x) - sorted_.begin());
    const auto consider = [&](std::size_t r) {
      const double gap = sorted_[r] - x;
      if (gap * gap > best_sq) return false;
      const Eigen::Index j = order_[r];
      const double d_sq = (vertices_.col(j) - p).squaredNorm();
      if (d_sq < best_sq || (d_sq == best_sq && j < best)) {
        best = j;
        best_sq = d_sq;
      }
      return true;
    };
    for (std::size_t r = start; r < sorted_.size() && consider(r); ++r) {}
    for (std::size_t r = start; r > 0 && consider(r - 1); --r) {}
    return best;
  }

 private:
  Eigen::Ref<const Eigen::MatrixXd> vertices_;
  Eigen::Index axis_ = 0;
  std::vector<Eigen::Index> order_;
  std::vector<double> sorted_;
};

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
  const VertexIndex index(orbit_vertices);
  Eigen::Index nearest = 0;
  for (Eigen::Index i = 0; i < q_samples.cols(); ++i) {
    // The nearest vertex, then the two segments at it: the nearest point of a densely sampled smooth closed curve lies
    // on one of them for samples nearer to the curve than its radius of curvature.
    nearest = index.nearest(q_samples.col(i), nearest);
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
