// A contact's dissipation and peak force (ContactRecord, from the integrator's quadrature of F n^T p' and its steps)
// against the closed form of a point mass on a linear spring striking the linear spring-damper plate.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "engine/common/number_text.hpp"
#include "engine/sim/run_scenario.hpp"
#include "engine/sim/scenario_setup.hpp"
#include "support/fixtures.hpp"

namespace nnm {
namespace {

constexpr double kMass_kg = 2.0, kSpring_N_m = 50.0;        // the slider and its joint's spring
constexpr double kPlateK_N_m = 6000.0, kPlateD_Ns_m = 40.0;  // the plate: damping ratio 0.18, under-damped
constexpr double kStart_m = 0.05;                            // released at rest 5 cm in front of the plate

// A slider on a prismatic joint along the base x axis (gravity along -z does no work on it), its spring's rest at
// x = 0, the TCP at the slider.
Robot spring_slider() {
  const std::filesystem::path dir = test::process_scratch_dir("contact_dissipation");
  std::ofstream(dir / "slider.urdf") << R"(<?xml version="1.0"?>
<robot name="slider">
  <link name="base"/>
  <link name="slider">
    <inertial><mass value=")" << kMass_kg << R"("/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>
  </link>
  <joint name="slide" type="prismatic">
    <parent link="base"/><child link="slider"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="100" velocity="10"/>
  </joint>
</robot>)";
  std::ofstream(dir / "slider.json") << R"({"name": "spring slider", "urdf": "slider.urdf", "joints": ["slide"],
    "elastic": {"default": {"type": "linear", "k": )" << kSpring_N_m << R"(}}, "sigma_deg": 0, "motor_inertia": 0.1,
    "friction": {"motor": 0, "link": 0}, "motor_pd": {"kp": 100, "kd": 1},
    "tcp": {"name": "tip", "link": "slider", "xyz": [0, 0, 0]}})";
  return load_robot(dir / "slider.json");
}

// The closed form: the mass meets the plate (the plane x = 0, facing +x) at v0 = x0 sqrt(k/m); inside, the penetration
// delta = -x obeys m delta'' + d delta' + (K + k) delta = 0 from (0, v0), so delta = (v0/w) e^(-s t) sin(w t) with
// s = d / 2m, w = sqrt((K + k)/m - s^2), and the plate's push F = K delta + d delta' = (v0/w) e^(-s t)
// (a sin(w t) + b cos(w t)), a = K - d s, b = d w. The plate only pushes, so it lets go where F = 0, at
// w t_end = pi - atan(b / a), before delta returns to 0 (the restitution exp(-zeta pi / sqrt(1 - zeta^2)) of a contact
// that ends at delta = 0 would overstate the rebound). Lost: (1/2) m v0^2 - (1/2) m delta'(t_end)^2 - (1/2) k
// delta(t_end)^2 (the compression left in the massless plate is lost with it). Peak where F' = 0:
// tan(w t_peak) = (a w - s b) / (s a + b w).
struct ClosedFormImpact {
  double lost_J = 0.0, peak_force_N = 0.0, duration_s = 0.0;
};

ClosedFormImpact closed_form_impact() {
  const double v0 = kStart_m * std::sqrt(kSpring_N_m / kMass_kg);
  const double s = kPlateD_Ns_m / (2.0 * kMass_kg);
  const double w = std::sqrt((kPlateK_N_m + kSpring_N_m) / kMass_kg - s * s);
  const double a = kPlateK_N_m - kPlateD_Ns_m * s, b = kPlateD_Ns_m * w;
  const auto delta = [&](double t) { return v0 / w * std::exp(-s * t) * std::sin(w * t); };
  const auto rate = [&](double t) { return v0 / w * std::exp(-s * t) * (w * std::cos(w * t) - s * std::sin(w * t)); };
  const auto force = [&](double t) { return kPlateK_N_m * delta(t) + kPlateD_Ns_m * rate(t); };
  ClosedFormImpact impact;
  impact.duration_s = (std::numbers::pi - std::atan(b / a)) / w;
  const double t_end = impact.duration_s;
  impact.lost_J = 0.5 * kMass_kg * (v0 * v0 - rate(t_end) * rate(t_end)) - 0.5 * kSpring_N_m * delta(t_end) * delta(t_end);
  impact.peak_force_N = force(std::atan((a * w - s * b) / (s * a + b * w)) / w);
  return impact;
}

TEST(ContactDissipation, PointMassOnALinearPlateMatchesTheClosedForm) {
  const Robot robot = spring_slider();
  SimulationRequest request;
  request.setup.sigma_rad = robot.sigma_default_rad;
  request.setup.q_eq_rad = Eigen::VectorXd::Zero(1);
  request.controller.params.emplace<FreeReleaseParams>();  // no link damping, the motor locked: only the plate takes energy
  ImpactParams plate(0.0, kPlateK_N_m, kPlateD_Ns_m);
  plate.oriented = true;
  plate.plane = {Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX()};
  request.impacts = plate;
  request.duration_s = 0.45;  // the mass arrives at t = (pi/2) sqrt(m/k) = 0.31 s and leaves 57 ms later
  request.sample_rate_Hz = 100.0;
  request.integrator = {1e-10, 1e-12, 1e-3};
  PreparedScenario scenario = prepare_scenario(robot, request, ModesResult{});
  scenario.x0(StateLayout{1}.q()) = kStart_m;
  const SimulationResult run = run_scenario(scenario, request, {});
  ASSERT_EQ(run.stop_reason, SimulationStopReason::completed) << run.stop_message;
  ASSERT_EQ(run.contacts.size(), 1u);
  const ContactRecord& contact = run.contacts.front();
  ASSERT_TRUE(contact.ended);

  const ClosedFormImpact exact = closed_form_impact();
  RecordProperty("dissipated_J", std::to_string(contact.dissipated_J) + " (closed form " + std::to_string(exact.lost_J) + ")");
  RecordProperty("peak_force_N", std::to_string(contact.peak_force_N) + " (closed form " + std::to_string(exact.peak_force_N) + ")");
  RecordProperty("peak_force_relative_error", number_text(contact.peak_force_N / exact.peak_force_N - 1.0));
  const double approach_J = 0.5 * kSpring_N_m * kStart_m * kStart_m;
  // The energy lost is 64 % of the approach energy (0.0625 J); the quadrature at rtol 1e-10 and the contact's
  // ends found by root finding give it to about 1e-9 J: 1e-8 of the approach energy leaves a margin of 10.
  EXPECT_GT(exact.lost_J, 0.3 * approach_J);
  EXPECT_NEAR(contact.dissipated_J, exact.lost_J, 1e-8 * approach_J);
  EXPECT_NEAR(contact.end_s - contact.begin_s, exact.duration_s, 1e-8);
  // The force at the vertex of the parabola through three step ends (steps of at most 1 ms, w = 54 rad/s): the vertex is
  // about w h^2 / 6 from the peak, where the force is short of it by w^2 (w h^2 / 6)^2 / 2 = (w h)^4 / 72 = 1.2e-7 of it
  // at most (1e-6 leaves a margin of 8; measured 1.1e-10), and below the exact peak, which no sample exceeds but for the
  // integration error.
  EXPECT_LE(contact.peak_force_N, exact.peak_force_N * (1.0 + 1e-8));
  EXPECT_GE(contact.peak_force_N, exact.peak_force_N * (1.0 - 1e-6));
  // The whole balance: what the arm lost is what the plate took (supplied energy w = w_c without friction or motors).
  EXPECT_NEAR(run.frames.back().supplied_energy_J, -exact.lost_J, 1e-8 * approach_J);
}

}  // namespace
}  // namespace nnm
