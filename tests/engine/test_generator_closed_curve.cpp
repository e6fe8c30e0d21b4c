// A generator that is a closed curve (issue 11's stuck design evaluations): at these David-like arm setups generator 1
// rises to about 0.3 J, turns back, and its q+ meets its q- (an orbit back at rest where it started after T/2, so at
// rest at T/4 too: a brake orbit of half the period traced twice). Beyond, the continuation retraced the same orbits
// with q+ and q- swapped, back through the equilibrium and round again, until its 50-point budget or its minimum step
// near E = 0 (7 to 15 s of CPU each). It now stops there, within 30 points, on the orbit where q+ meets q-.
#include <gtest/gtest.h>

#include "engine/modes/modes.hpp"
#include "support/david_arm.hpp"
#include "support/test_constants.hpp"

namespace nnm {
namespace {

using test::kRad;

struct ClosedSetup {
  const char* name;
  Eigen::Vector4d sigma_deg, q_eq_deg;
};

class ClosedGenerator : public testing::TestWithParam<ClosedSetup> {};

TEST_P(ClosedGenerator, StopsWhereQPlusMeetsQMinus) {
  ModesRequest request;
  request.setup.sigma_rad = kRad * GetParam().sigma_deg;
  request.setup.q_eq_rad = kRad * GetParam().q_eq_deg;
  request.generators = {1};
  request.max_energy_J = 0.5;  // the study's design energy, out of this generator's reach
  const ModesResult result = compute_modes(test::david_arm(), request);
  const GeneratorResult& g = result.generators.at(0);
  ASSERT_EQ(g.stop_reason, StopReason::closed_curve) << g.stop_detail;
  EXPECT_LE(g.points.size(), 30u);
  double highest_J = 0.0, largest_amplitude_rad = 0.0;
  for (const GeneratorPoint& p : g.points) {
    highest_J = std::max(highest_J, p.energy_J);
    largest_amplitude_rad = std::max(largest_amplitude_rad, (p.q_plus_rad - result.equilibrium.q_rad).norm());
    EXPECT_LT(p.residual_rad_s, 1e-9);
  }
  EXPECT_LT(highest_J, request.max_energy_J);
  EXPECT_NE(g.stop_detail.find("q+ meets q-"), std::string::npos) << g.stop_detail;

  // The last orbit: q+ = q- to the landing's accuracy (the stroke's part along the last point's stroke below 1e-4 of
  // it, so 1e-4 of the amplitude; measured 3e-7 rad, the landing aiming at the middle of that window), and so
  // (reversibility, not imposed by the shooting) at rest at T/4, the middle sample of its half period: its speed there
  // is first order in |q+ - q-|, 1e-3 of the fastest leaves a factor 10 for the orbit's frequency content (measured
  // 1e-6).
  const GeneratorPoint& last = g.points.back();
  EXPECT_LT((last.q_plus_rad - last.q_minus_rad).norm(), 1e-4 * largest_amplitude_rad);
  const Eigen::MatrixXd& qd = last.orbit.qd_rad_s;
  const double fastest_rad_s = qd.colwise().norm().maxCoeff();
  EXPECT_LT(qd.col(qd.cols() / 2).norm(), 1e-3 * fastest_rad_s);
  std::printf("[ %s ] %zu points, highest %.4g J, |q+ - q-| %.3g rad, |qd(T/4)| / max |qd| %.3g\n", GetParam().name,
              g.points.size(), highest_J, (last.q_plus_rad - last.q_minus_rad).norm(),
              qd.col(qd.cols() / 2).norm() / fastest_rad_s);
}

// Polish evaluations of the 256-sample study design (examples/design_david_arm.json, seed 1) near the box's corner.
const auto kName = [](const testing::TestParamInfo<ClosedSetup>& info) { return std::string(info.param.name); };
INSTANTIATE_TEST_SUITE_P(
    David, ClosedGenerator,
    testing::Values(ClosedSetup{"PointBudget", {4.467079958253324, 2.9092622645471637, 10.0, 0.0},
                                {-20.0, 9.863680047602811, -15.0, 110.0}},
                    ClosedSetup{"MinStep", {4.2028140542137535, 3.214266758866384, 9.950224075584694, 1.3763650950346484},
                                {-20.0, 12.133587925139322, -14.630081893884212, 110.0}}),
    kName);

}  // namespace
}  // namespace nnm
