// The frames' evaluated signals (u, E, d, p_WTcp, F) interpolated between the integrator's step ends
// (FrameSignals::interpolated, engine/sim/frame_output) against the loop evaluated exactly at every frame's
// interpolated state (FrameSignals::exact),
// on bench_sim's three runs: the state part of every frame is bit-identical, each signal within a few times the
// tolerance; and StepEndHistory's interpolant against polynomials it must reproduce.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "engine/sim/run_scenario.hpp"
#include "engine/sim/scenario_setup.hpp"
#include "engine/sim/step_end_history.hpp"
#include "support/bench_plate.hpp"
#include "support/david_arm.hpp"

namespace nnm {
namespace {

enum class Run { energy_pumping, energy_pumping_impacts, esp_tracking };

// bench_sim's requests: candidate 2's lowest mode at 2 J, frames at 1 kHz, the default tolerances.
SimulationRequest bench_request(Run run) {
  const Preset& preset = test::david_arm().preset("candidate 2");
  SimulationRequest r;
  r.setup.sigma_rad = preset.sigma_rad;
  r.setup.q_eq_rad = preset.q_eq_rad;
  r.controller.target = ModeTarget{1, 2.0};
  if (run == Run::esp_tracking) {
    r.initial.kind = InitialState::Kind::equilibrium;
    r.controller.params = EspTrackingParams{};
  } else {
    r.initial.kind = InitialState::Kind::on_generator;
    r.initial.mode = *r.controller.target;
    r.controller.params = EnergyPumpingParams{};
  }
  r.duration_s = 10.0;
  r.sample_rate_Hz = 1000.0;
  return r;
}

struct Runs {
  SimulationResult interpolated, exact;
};

Runs run_both(Run run) {
  const Robot& robot = test::david_arm();
  SimulationRequest request = bench_request(run);
  const ModesResult modes = compute_needed_modes(robot, request, modes_needed(robot, request));
  if (run == Run::energy_pumping_impacts) request.impacts = test::plate_under_palm(robot, request, modes);
  Runs runs;
  PreparedScenario first = prepare_scenario(robot, request, modes);
  runs.interpolated = run_scenario(first, request, {}, FrameSignals::interpolated);
  PreparedScenario second = prepare_scenario(robot, request, modes);
  runs.exact = run_scenario(second, request, {}, FrameSignals::exact);
  return runs;
}

// One signal of a frame, for the comparison.
struct Signal {
  std::string name;
  std::function<double(const SimulationFrame&)> value;
};

std::vector<Signal> signals(int n) {
  std::vector<Signal> all;
  for (int i = 0; i < n; ++i)
    all.push_back({"u_Nm(" + std::to_string(i) + ")", [i](const SimulationFrame& f) { return f.u_Nm(i); }});
  all.push_back({"energy_J", [](const SimulationFrame& f) { return f.energy_J; }});
  all.push_back({"link_damping_Nms_rad", [](const SimulationFrame& f) { return f.link_damping_Nms_rad; }});
  for (int k = 0; k < 3; ++k)
    all.push_back({"p_WTcp_W(" + std::to_string(k) + ")", [k](const SimulationFrame& f) { return f.p_WTcp_W(k); }});
  all.push_back({"contact_force_N", [](const SimulationFrame& f) { return f.contact_force_N; }});
  return all;
}

class FrameSignalsRun : public ::testing::TestWithParam<Run> {};

TEST_P(FrameSignalsRun, InterpolatedSignalsMatchTheExactEvaluation) {
  const Runs runs = run_both(GetParam());
  const SimulationResult& a = runs.interpolated;
  const SimulationResult& b = runs.exact;
  ASSERT_EQ(a.stop_reason, SimulationStopReason::completed) << a.stop_message;
  ASSERT_EQ(b.stop_reason, SimulationStopReason::completed) << b.stop_message;
  // The frames never feed back into the integration: the same steps, and the state part of each frame bit for bit.
  ASSERT_EQ(a.solver.steps, b.solver.steps);
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (std::size_t k = 0; k < a.frames.size(); ++k) {
    const SimulationFrame &f = a.frames[k], &g = b.frames[k];
    ASSERT_EQ(f.t_s, g.t_s);
    ASSERT_EQ(f.q_rad, g.q_rad) << "t = " << f.t_s;
    ASSERT_EQ(f.qd_rad_s, g.qd_rad_s) << "t = " << f.t_s;
    ASSERT_EQ(f.theta_rad, g.theta_rad) << "t = " << f.t_s;
    ASSERT_EQ(f.thetad_rad_s, g.thetad_rad_s) << "t = " << f.t_s;
    ASSERT_EQ(f.supplied_energy_J, g.supplied_energy_J) << "t = " << f.t_s;
  }
  // Both values are the signal at the true state to about the tolerance: the exact one through the dense output's
  // error (the error test holds the weighted RMS of 18 components near rtol |x|, so one component up to sqrt(18)
  // rtol |x|), the interpolated one through the polynomial's, of the same order and size (frame_output.cpp). In the
  // signal's units rtol |x| is about rtol times the signal's range over the run, so the bound is 5 rtol x range
  // (measured: up to 1.33, the torques with impacts; E 0.91; p_WTcp 0.05). A constant signal (d here) has range 0
  // and must come out exact.
  const double rtol = bench_request(GetParam()).integrator.relative_tolerance;
  std::size_t interpolated = 0;  // frames whose u differs at all: their signals came from the step ends
  for (std::size_t k = 0; k < a.frames.size(); ++k) interpolated += a.frames[k].u_Nm != b.frames[k].u_Nm;
  std::ostringstream record;
  record << interpolated << " of " << a.frames.size() << " frames interpolated; ";
  for (const Signal& s : signals(static_cast<int>(a.frames.front().u_Nm.size()))) {
    double low = s.value(b.frames.front()), high = low, worst = 0.0, worst_t = 0.0;
    for (std::size_t k = 0; k < a.frames.size(); ++k) {
      const double exact = s.value(b.frames[k]);
      low = std::min(low, exact);
      high = std::max(high, exact);
      const double deviation = std::abs(s.value(a.frames[k]) - exact);
      if (deviation > worst) {
        worst = deviation;
        worst_t = a.frames[k].t_s;
      }
    }
    const double range = high - low;
    EXPECT_LE(worst, 5.0 * rtol * range) << s.name << " at t = " << worst_t << " s, range " << range;
    record << s.name << " " << worst << " at " << worst_t << " s (" << worst / (rtol * range) << " rtol x range "
           << range << "); ";
  }
  // Steps of 2.5 ms on average against frames 1 ms apart: most frames interpolate (measured: EP 99 %, with impacts
  // 83 %, ESP 99 %), else the comparison above would check nothing.
  EXPECT_GT(interpolated, a.frames.size() / 3);
  // The energy balance is read at the frames: about as good as with exact frames (the metric's scale, 1e-5 J).
  EXPECT_NEAR(a.metrics.energy_balance_error_J, b.metrics.energy_balance_error_J, 1e-6);
  record << "energy balance " << a.metrics.energy_balance_error_J << " J (exact frames "
         << b.metrics.energy_balance_error_J << " J)";
  RecordProperty("deviations", record.str());
}

// The interpolant through nodes t_i of degree m interpolates t^(m+1) with the error prod_i (t - t_i) exactly (the
// leading coefficient 1 times the nodal polynomial) and lower powers exactly: checks its degree, its nodes (the last
// ones), and that a node is evaluated once. Values: t^(m+1), t^m, and a constant, which must come out bit for bit.
struct PowerValues {
  int degree = 0;  // m
  int evaluations = 0;
  void operator()(double t, const Eigen::VectorXd&, Eigen::Ref<Eigen::VectorXd> out) {
    ++evaluations;
    out << std::pow(t, degree + 1), std::pow(t, degree), 0.1;
  }
};

void expect_interpolates_powers(const StepEndHistory& history, const std::vector<double>& nodes_s, int degree,
                                double t) {
  Eigen::VectorXd value(3);
  history.interpolate(t, value);
  double nodal = 1.0;
  for (std::size_t i = nodes_s.size() - (degree + 1); i < nodes_s.size(); ++i) nodal *= t - nodes_s[i];
  // Rounding: values up to 2.4^6 = 190, differences of them over node gaps of 0.1: about 1e-13 relative to 190.
  EXPECT_NEAR(value(0), std::pow(t, degree + 1) - nodal, 1e-11) << "degree " << degree << ", t = " << t;
  EXPECT_NEAR(value(1), std::pow(t, degree), 1e-11) << "degree " << degree << ", t = " << t;
  EXPECT_EQ(value(2), 0.1);
}

TEST(StepEndHistory, InterpolatesThroughTheLastNodesWithTheStepsOrder) {
  const std::vector<double> nodes_s = {0.0, 0.3, 0.5, 1.1, 1.2, 1.9, 2.4};  // uneven, one more than it keeps
  const Eigen::VectorXd x = Eigen::VectorXd::Zero(2);
  StepEndHistory history(2, 3);
  PowerValues values;
  history.restart(nodes_s[0], x);
  history.push(nodes_s[1], x);
  // Two nodes since the restart: a line, whatever the order.
  values.degree = 1;
  history.prepare(5, std::ref(values));
  EXPECT_EQ(values.evaluations, 2);
  expect_interpolates_powers(history, {nodes_s[0], nodes_s[1]}, 1, 0.17);
  for (std::size_t k = 2; k < nodes_s.size(); ++k) history.push(nodes_s[k], x);
  EXPECT_DOUBLE_EQ(history.last_step_s(), 0.5);
  for (int degree = 1; degree <= 5; ++degree) {
    PowerValues powers{degree, 0};
    history.restart(nodes_s[0], x);
    for (std::size_t k = 1; k < nodes_s.size(); ++k) history.push(nodes_s[k], x);
    history.prepare(degree, std::ref(powers));
    EXPECT_EQ(powers.evaluations, degree + 1);
    for (double t : {1.9, 2.0, 2.17, 2.4}) expect_interpolates_powers(history, nodes_s, degree, t);
  }
  // One more step (the last pass evaluated the other nodes with the same powers): only its end is evaluated.
  PowerValues quintic{5, 0};
  history.push(2.5, x);
  history.prepare(5, std::ref(quintic));
  EXPECT_EQ(quintic.evaluations, 1);
  expect_interpolates_powers(history, {0.3, 0.5, 1.1, 1.2, 1.9, 2.4, 2.5}, 5, 2.45);
}

INSTANTIATE_TEST_SUITE_P(BenchSim, FrameSignalsRun,
                         ::testing::Values(Run::energy_pumping, Run::energy_pumping_impacts, Run::esp_tracking),
                         [](const ::testing::TestParamInfo<Run>& info) {
                           switch (info.param) {
                             case Run::energy_pumping: return std::string("energy_pumping");
                             case Run::energy_pumping_impacts: return std::string("energy_pumping_impacts");
                             case Run::esp_tracking: return std::string("esp_tracking");
                           }
                           return std::string();
                         });

}  // namespace
}  // namespace nnm
