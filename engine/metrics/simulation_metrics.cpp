#include "engine/metrics/simulation_metrics.hpp"

#include <algorithm>
#include <cmath>

#include "engine/metrics/distance_to_mode.hpp"
#include "engine/metrics/energy_error.hpp"
#include "engine/metrics/mechanical_power.hpp"
#include "engine/metrics/palm_consistency.hpp"
#include "engine/metrics/saturation.hpp"

namespace nnm {
namespace {

Eigen::Matrix3Xd palm_points(const std::vector<PalmMark>& marks, PalmMark::Kind kind, double settle_time_s) {
  std::vector<Eigen::Vector3d> points;
  for (const PalmMark& mark : marks)
    if (mark.kind == kind && mark.t_s >= settle_time_s) points.push_back(mark.p_WTcp_W);
  Eigen::Matrix3Xd p(3, points.size());
  for (std::size_t j = 0; j < points.size(); ++j) p.col(j) = points[j];
  return p;
}

}  // namespace

SimulationMetrics simulation_metrics(const std::vector<SimulationFrame>& frames, const std::vector<PalmMark>& marks,
                                     const MetricWindows& windows, double energy_target_J,
                                     const Eigen::MatrixXd& orbit_vertices_rad, bool impacts,
                                     const std::vector<SaturationInterval>& saturation) {
  SimulationMetrics metrics;
  metrics.settle_time_s = windows.settle_time_s;
  const Eigen::Index count = static_cast<Eigen::Index>(frames.size());
  if (count == 0) return metrics;
  const Eigen::Index n = frames.front().q_rad.size();
  saturation_totals(saturation, static_cast<int>(n), metrics.saturated_time_s, metrics.saturation_count);
  Eigen::VectorXd t(count), energy(count);
  Eigen::MatrixXd u(n, count), thetad(n, count);
  double balance = 0.0;
  for (Eigen::Index k = 0; k < count; ++k) {
    const SimulationFrame& f = frames[k];
    t(k) = f.t_s;
    energy(k) = f.energy_J;
    u.col(k) = f.u_Nm;
    thetad.col(k) = f.thetad_rad_s;
    balance = std::max(balance, std::abs(f.energy_J - frames.front().energy_J - f.supplied_energy_J));
  }
  metrics.energy_balance_error_J = balance;
  metrics.final_energy_J = energy(count - 1);
  if (std::isfinite(energy_target_J)) {
    const EnergyErrorBand band = energy_error_band(t, energy, energy_target_J, windows.settle_time_s);
    metrics.energy_error_ss_mean_J = band.mean_J;
    metrics.energy_error_ss_rms_J = band.rms_J;
    metrics.energy_error_ss_min_J = band.min_J;
    metrics.energy_error_ss_max_J = band.max_J;
  }
  if (orbit_vertices_rad.cols() > 0) {
    std::vector<Eigen::Index> steady;
    for (Eigen::Index k = 0; k < count; ++k)
      if (t(k) >= windows.settle_time_s) steady.push_back(k);
    Eigen::MatrixXd q(n, static_cast<Eigen::Index>(steady.size()));
    for (std::size_t j = 0; j < steady.size(); ++j) q.col(j) = frames[steady[j]].q_rad;
    metrics.distance_to_mode_rad = distance_to_mode_rms(q, orbit_vertices_rad);
  }
  Eigen::Matrix3Xd palm;
  if (impacts) {
    palm = palm_points(marks, PalmMark::Kind::plate_crossing, windows.settle_time_s);
  } else {
    const Eigen::Matrix3Xd plus = palm_points(marks, PalmMark::Kind::rest_plus, windows.settle_time_s);
    const Eigen::Matrix3Xd minus = palm_points(marks, PalmMark::Kind::rest_minus, windows.settle_time_s);
    const bool plus_lower = minus.cols() == 0 || (plus.cols() > 0 && plus.row(2).mean() <= minus.row(2).mean());
    palm = plus_lower ? plus : minus;
  }
  metrics.palm_samples = static_cast<int>(palm.cols());
  metrics.palm_var_xy_m2 = palm_variance_xy(palm);
  metrics.mechanical_power_W = mean_mechanical_power(t, u, thetad, windows.power_start_s, windows.power_end_s);
  return metrics;
}

}  // namespace nnm
