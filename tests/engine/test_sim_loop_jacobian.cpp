// The closed loop's Jacobian d x'/d x (ClosedLoop::jacobian: AD, with q'' from the analytical derivatives of ABA)
// against central differences of its right-hand side, an independent route, on the David-like arm's Energy Pumping
// loop away from and in contact with a plate.
#include <gtest/gtest.h>

#include "engine/common/number_text.hpp"
#include "support/closed_loop_runs.hpp"

namespace nnm {
namespace {

// The largest entry error of J against central differences, relative to the largest entry of its row (plus one).
// Steps of 1e-6 (1 + |x_j|): truncation h^2 f''' / 6 and rounding eps |f| / h both near 1e-10 of the row's scale.
double largest_relative_error(ClosedLoop& loop, const Eigen::VectorXd& x, double t) {
  const int size = static_cast<int>(x.size());
  Eigen::MatrixXd J(size, size), J_differences(size, size);
  loop.jacobian(t, x, J);
  Eigen::VectorXd x_step = x, f_plus(size), f_minus(size);
  for (int j = 0; j < size; ++j) {
    const double h = 1e-6 * (1.0 + std::abs(x(j)));
    x_step(j) = x(j) + h;
    loop.rhs(t, x_step, f_plus);
    x_step(j) = x(j) - h;
    loop.rhs(t, x_step, f_minus);
    x_step(j) = x(j);
    J_differences.col(j) = (f_plus - f_minus) / (2.0 * h);
  }
  double worst = 0.0;
  for (int i = 0; i < size; ++i) {
    const double scale = 1.0 + J_differences.row(i).lpNorm<Eigen::Infinity>();
    worst = std::max(worst, (J.row(i) - J_differences.row(i)).lpNorm<Eigen::Infinity>() / scale);
  }
  return worst;
}

TEST(LoopJacobian, MatchesCentralDifferencesOfTheRightHandSide) {
  for (const bool with_plate : {false, true}) {
    const test::EnergyPumpingLoopRuns runs(with_plate);
    runs.with_loop([&](ClosedLoop& loop, const Eigen::VectorXd& x0) {
      // Moving (a quarter second along the orbit), and pressed into the plate where there is one.
      Eigen::VectorXd x = x0;
      Eigen::VectorXd xdot(x.size());
      for (int k = 0; k < 250; ++k) {
        loop.rhs(1e-3 * k, x, xdot);
        x += 1e-3 * xdot;
      }
      if (with_plate) {
        loop.set_plate_flags(true, true);
        ASSERT_NE(loop.contact_force_N(x), 0.0);  // the plate's force (here pulling, the loop is away from it) counts
      }
      const double error = largest_relative_error(loop, x, 0.25);
      RecordProperty(with_plate ? "error_in_contact" : "error_free", number_text(error));
      // The differences' own error is about 1e-10 of a row's scale (above; measured 2.4e-10 in both cases): 1e-6
      // leaves a margin and still fails a wrong derivative (without the M^-1 d tau term: 1.0 and 1.07).
      EXPECT_LT(error, 1e-6) << (with_plate ? "in contact" : "free");
    });
  }
}

}  // namespace
}  // namespace nnm
