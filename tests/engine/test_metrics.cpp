// Metrics of physics.md 5 against exact values: energy-error band of a sampled sine, point-to-polyline distances in
// closed form, the phase-free distance to a circle, the unbiased variance (study 4.15), the mean |u theta'| power.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>

#include "engine/metrics/distance_to_mode.hpp"
#include "engine/metrics/energy_error.hpp"
#include "engine/metrics/mechanical_power.hpp"
#include "engine/metrics/metric_window_warnings.hpp"
#include "engine/metrics/palm_consistency.hpp"
#include "support/test_constants.hpp"

namespace nnm {
namespace {

using test::kPi;

TEST(EnergyErrorBand, SampledSineOverWholePeriods) {
  // E = E_d + A sin(2 pi t) sampled 100 times per period over t in [0, 4) after settling at t = 1: over whole periods
  // the sampled mean is 0 and the mean of sin^2 is 1/2 exactly (discrete orthogonality), the peaks are samples.
  const int count = 400;
  Eigen::VectorXd t(count), E(count);
  for (int k = 0; k < count; ++k) {
    t(k) = k / 100.0;
    E(k) = 2.0 + 0.3 * std::sin(2.0 * kPi * t(k));
  }
  const EnergyErrorBand band = energy_error_band(t, E, 2.0, 1.0);
  EXPECT_EQ(band.samples, 300);
  EXPECT_NEAR(band.mean_J, 0.0, 1e-15);                   // rounding of 300 terms of size 0.3
  EXPECT_NEAR(band.rms_J, 0.3 / std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(band.max_J, 0.3, 1e-15);
  EXPECT_NEAR(band.min_J, -0.3, 1e-15);
  EXPECT_EQ(energy_error_band(t, E, 2.0, 10.0).samples, 0);
  EXPECT_TRUE(std::isnan(energy_error_band(t, E, 2.0, 10.0).rms_J));
}

TEST(DistanceToPolyline, ClosedFormCases) {
  // The unit square, closed: an inside point is nearest to the nearest side; an outside corner point to the vertex.
  Eigen::MatrixXd square(2, 4);
  square << 0, 1, 1, 0,
            0, 0, 1, 1;
  EXPECT_DOUBLE_EQ(distance_to_polyline(Eigen::Vector2d(0.5, 0.2), square, true), 0.2);
  EXPECT_DOUBLE_EQ(distance_to_polyline(Eigen::Vector2d(-0.2, 0.5), square, true), 0.2);  // the closing side
  EXPECT_DOUBLE_EQ(distance_to_polyline(Eigen::Vector2d(-0.2, 0.5), square, false), std::hypot(0.2, 0.5));
  EXPECT_DOUBLE_EQ(distance_to_polyline(Eigen::Vector2d(2.0, 2.0), square, true), std::sqrt(2.0));
  // One vertex: the distance to that point.
  EXPECT_DOUBLE_EQ(distance_to_polyline(Eigen::Vector2d(3.0, 4.0), Eigen::MatrixXd::Zero(2, 1), false), 5.0);
}

TEST(DistanceToMode, PhaseFreeDistanceToACircle) {
  // A circle of radius 0.3 rad in the (q1, q3) plane of a 4-joint space, M = 1024 vertices. Samples on a circle of
  // radius 0.31 at arbitrary phases (not the vertices' phases), offset 0.004 along q2 too: each distance is
  // sqrt(0.01^2 + 0.004^2) up to the chord error r (1 - cos(pi / M)) = 1.4e-6 rad.
  const int m = 1024, samples = 777;
  Eigen::MatrixXd orbit(4, m), q(4, samples);
  for (int j = 0; j < m; ++j) orbit.col(j) << 0.3 * std::cos(2 * kPi * j / m), 0.0, 0.3 * std::sin(2 * kPi * j / m), 1.0;
  for (int k = 0; k < samples; ++k) {
    const double phase = 0.123 + 17.0 * k / samples;
    q.col(k) << 0.31 * std::cos(phase), 0.004, 0.31 * std::sin(phase), 1.0;
  }
  EXPECT_NEAR(distance_to_mode_rms(q, orbit), std::hypot(0.01, 0.004), 1.5e-6);
  EXPECT_TRUE(std::isnan(distance_to_mode_rms(Eigen::MatrixXd(4, 0), orbit)));
}

TEST(DistanceToMode, NearestVertexSearchEqualsTheFullScan) {
  // A figure-eight-like curve that passes near itself (q1 = 0 twice per period, q2 crossing), with samples scattered
  // by 0.05 rad: each sample's nearest vertex by the windowed search must be the full scan's (the result the same to
  // the last bit, as the arithmetic per vertex is the same), also for samples far from the curve.
  const int m = 1500, samples = 4000;
  Eigen::MatrixXd orbit(4, m), q(4, samples);
  for (int j = 0; j < m; ++j) {
    const double s = 2 * kPi * j / m;
    orbit.col(j) << 0.3 * std::sin(s), 0.2 * std::sin(2 * s), 0.05 * std::cos(s), 0.01 * std::cos(3 * s);
  }
  for (int k = 0; k < samples; ++k) {
    const double s = 2 * kPi * 5.37 * k / samples;
    q.col(k) << 0.3 * std::sin(s) + 0.05 * std::cos(7.1 * s), 0.2 * std::sin(2 * s) + 0.05 * std::sin(3.3 * k),
        0.05 * std::cos(s), (k % 97 == 0) ? 2.0 : 0.0;
  }
  double full_scan_sq = 0.0;
  for (int k = 0; k < samples; ++k) {
    Eigen::Index nearest = 0;
    (orbit.colwise() - q.col(k)).colwise().squaredNorm().minCoeff(&nearest);
    const Eigen::Index before = (nearest + m - 1) % m, after = (nearest + 1) % m;
    const double d_before = distance_to_polyline(q.col(k), orbit(Eigen::all, {before, nearest}), false);
    const double d_after = distance_to_polyline(q.col(k), orbit(Eigen::all, {nearest, after}), false);
    full_scan_sq += std::pow(std::min(d_before, d_after), 2);
  }
  EXPECT_NEAR(distance_to_mode_rms(q, orbit), std::sqrt(full_scan_sq / samples), 1e-15);
}

TEST(PalmConsistency, UnbiasedVariance) {
  // x = 1, 2, 3, 4: mean 2.5, sum of squares 5, Var = 5 / 3; y = 0, 0, 0, 2: Var = (3 * 0.25 + 2.25) / 3 = 1.
  Eigen::Matrix3Xd p(3, 4);
  p << 1, 2, 3, 4,
       0, 0, 0, 2,
       9, 8, 7, 6;
  const Eigen::Vector2d var = palm_variance_xy(p);
  EXPECT_DOUBLE_EQ(var.x(), 5.0 / 3.0);
  EXPECT_DOUBLE_EQ(var.y(), 1.0);
  EXPECT_TRUE(palm_variance_xy(p.leftCols(1)).array().isNaN().all());
}

TEST(MechanicalPower, MeanOfAbsoluteMotorPower) {
  // u = (2, -1), theta' = (sin 2 pi t, 3 cos 2 pi t): sum |u theta'| averages 2 (2/pi) + 3 (2/pi) = 10/pi over whole
  // periods. Trapezoidal rule at 1 kHz on [5, 10]: error below h^2 max|f''| / 12 ~ 1e-6 W plus the kinks of |.|,
  // where it is first order in h over an O(h) interval: O(h^2) per kink, 20 kinks -> about 1e-5 W.
  const int count = 10001;
  Eigen::VectorXd t(count);
  Eigen::MatrixXd u(2, count), thetad(2, count);
  for (int k = 0; k < count; ++k) {
    t(k) = k * 1e-3;
    u.col(k) << 2.0, -1.0;
    thetad.col(k) << std::sin(2 * kPi * t(k)), 3.0 * std::cos(2 * kPi * t(k));
  }
  EXPECT_NEAR(mean_mechanical_power(t, u, thetad, 5.0, 10.0), 10.0 / kPi, 2e-5);
  EXPECT_TRUE(std::isnan(mean_mechanical_power(t, u, thetad, 20.0, 30.0)));
}

// The study's windows (steady state from 5 s, power over 5 .. 10 s) against runs that end before, inside and after them.
TEST(MetricWindowWarnings, NameTheWindowsARunEndedBefore) {
  const MetricWindows study;
  const auto fields = [&](double end_time_s, const MetricWindows& windows) {
    std::vector<std::string> names;
    for (const InputWarning& w : metric_window_warnings(windows, end_time_s)) names.push_back(w.field);
    return names;
  };
  using Fields = std::vector<std::string>;
  EXPECT_EQ(fields(3.0, study), (Fields{"metrics.settle_time", "metrics.power_window"}));
  EXPECT_EQ(fields(7.0, study), (Fields{"metrics.power_window"}));
  EXPECT_EQ(fields(10.0, study), Fields{});
  EXPECT_EQ(fields(3.0, MetricWindows{1.0, 1.0, 2.0}), Fields{});
  const std::vector<InputWarning> cut = metric_window_warnings(study, 7.0);
  EXPECT_NE(cut.front().message.find("mean over 5 .. 7 s"), std::string::npos) << cut.front().message;
  const std::vector<InputWarning> early = metric_window_warnings(study, 3.0);
  EXPECT_NE(early.back().message.find("the power is null"), std::string::npos) << early.back().message;
}

}  // namespace
}  // namespace nnm
