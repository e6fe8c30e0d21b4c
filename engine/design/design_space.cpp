#include "engine/design/design_space.hpp"

#include <boost/random/sobol.hpp>
#include <random>

namespace nnm {

DesignVariables::DesignVariables(const DesignSpace& space) : space_(space) {
  const int n = static_cast<int>(space.sigma_rad.size());
  for (int i = 0; i < n && !(space.sigma_shared && i > 0); ++i)
    if (!space.sigma_rad[i].fixed()) free_.push_back({true, i, space.sigma_rad[i]});
  for (int i = 0; i < static_cast<int>(space.equilibrium_rad.size()); ++i)
    if (!space.equilibrium_rad[i].fixed()) free_.push_back({false, i, space.equilibrium_rad[i]});
}

DesignSetup DesignVariables::setup_at(const Eigen::VectorXd& x) const {
  const int n = static_cast<int>(space_.sigma_rad.size());
  DesignSetup setup;
  Eigen::VectorXd& sigma = setup.request.sigma_rad;
  sigma.resize(n);
  Eigen::VectorXd equilibrium(n);
  for (int i = 0; i < n; ++i) sigma(i) = space_.sigma_rad[i].lower, equilibrium(i) = space_.equilibrium_rad[i].lower;
  for (int v = 0; v < count(); ++v) {
    const Variable& var = free_[v];
    // Exactly the ends at x = 0 and x = 1 (a grid's first and last points).
    const double value = (1.0 - x(v)) * var.interval.lower + x(v) * var.interval.upper;
    if (!var.sigma) equilibrium(var.joint) = value;
    else if (space_.sigma_shared) sigma.setConstant(value);
    else sigma(var.joint) = value;
  }
  (space_.equilibrium == DesignEquilibrium::link ? setup.request.q_eq_rad : setup.request.theta_rad) = equilibrium;
  return setup;
}

Eigen::VectorXd DesignVariables::unit_of(const DesignSetup& setup) const {
  const SetupRequest& r = setup.request;
  const Eigen::VectorXd& equilibrium = space_.equilibrium == DesignEquilibrium::link ? *r.q_eq_rad : *r.theta_rad;
  Eigen::VectorXd x(count());
  for (int v = 0; v < count(); ++v) {
    const Variable& var = free_[v];
    const double value = var.sigma ? r.sigma_rad(var.joint) : equilibrium(var.joint);
    x(v) = (value - var.interval.lower) / (var.interval.upper - var.interval.lower);
  }
  return x;
}

std::vector<Eigen::VectorXd> sobol_sample(int dimension, int count, std::uint32_t seed) {
  std::vector<Eigen::VectorXd> points;
  if (dimension == 0) return std::vector<Eigen::VectorXd>(std::min(count, 1), Eigen::VectorXd());
  boost::random::sobol_engine<std::uint32_t, 32> sobol(dimension);
  std::mt19937 shift_bits(seed);  // mt19937's sequence is fixed by the standard: the same shift on every platform
  std::vector<std::uint32_t> shift(dimension);
  for (std::uint32_t& s : shift) s = static_cast<std::uint32_t>(shift_bits());
  for (int j = 0; j < count; ++j) {
    Eigen::VectorXd x(dimension);
    // The midpoint of each 2^-32 cell keeps x strictly inside (0, 1).
    for (int d = 0; d < dimension; ++d) x(d) = ((sobol() ^ shift[d]) + 0.5) * 0x1p-32;
    points.push_back(std::move(x));
  }
  return points;
}

std::vector<Eigen::VectorXd> grid_sample(const std::vector<int>& points, std::vector<std::vector<int>>& grid_index) {
  const int dimension = static_cast<int>(points.size());
  int count = 1;
  for (int n : points) count *= n;
  std::vector<Eigen::VectorXd> unit(count, Eigen::VectorXd(dimension));
  grid_index.assign(count, std::vector<int>(dimension));
  for (int j = 0; j < count; ++j)
    for (int d = dimension - 1, rest = j; d >= 0; rest /= points[d], --d) {
      const int i = rest % points[d];
      grid_index[j][d] = i;
      unit[j](d) = static_cast<double>(i) / (points[d] - 1);  // i = n - 1 gives exactly 1: the upper end
    }
  return unit;
}

}  // namespace nnm
