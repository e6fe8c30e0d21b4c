// Hunt-Crossley contact and plates of any orientation (issue 14) on the FSJ pendulum (one joint about y, TCP 1 m below
// it): the restitution of a single impact against Hunt-Crossley's closed form, and a tilted plate with gravity rotated
// alike equal to the horizontal plate, the motion rotated by the same angle.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "engine/dynamics/crba.hpp"
#include "engine/dynamics/kinematics.hpp"
#include "engine/sim/run_scenario.hpp"
#include "engine/sim/scenario_setup.hpp"
#include "support/fixtures.hpp"

namespace nnm {
namespace {

Robot fsj_pendulum() { return load_robot(test::source_dir() / "tests" / "fixtures" / "fsj_pendulum.json"); }

// Released at rest at q+ of the pendulum's orbit of 0.5 J (|q+| about 0.08 rad), motors locked, no friction: the
// energy changes only at the plate.
SimulationRequest conservative_release(const Robot& robot, double q_eq_rad) {
  SimulationRequest request;
  request.setup.sigma_rad = robot.sigma_default_rad;
  request.setup.q_eq_rad = Eigen::VectorXd::Constant(1, q_eq_rad);
  request.initial.kind = InitialState::Kind::on_generator;
  request.initial.mode = {1, 0.5};
  request.controller.params = FreeReleaseParams{0.0, MotorHoldKind::locked};
  request.friction.motor_Nms_rad = Eigen::VectorXd::Zero(1);
  request.friction.link_Nms_rad = Eigen::VectorXd::Zero(1);
  request.duration_s = 0.5;
  request.sample_rate_Hz = 1000.0;
  request.integrator = {1e-10, 1e-12, 1e-3};
  return request;
}

// Hunt-Crossley's restitution for an impact at approach speed v (Marhefka & Orin 1999, from m v dv/ddelta =
// -delta^n (k + lambda v) integrated over the contact, whose ends both have delta = 0): with x = lambda v / k,
// x_out - ln(1 + x_out) = x_in - ln(1 + x_in), x_out in (-1, 0), e = -x_out / x_in, whatever the mass and n. For small
// x_in, 1 - e = (2/3) x_in + O(x_in^2) (Hunt & Crossley's lambda = (3/2) alpha k with 1 - e = alpha v).
double hunt_crossley_restitution(double x_in) {
  const auto f = [](double x) { return x - std::log1p(x); };
  double lower = -1.0 + 1e-15, upper = 0.0;  // f falls from +inf to 0 on (-1, 0)
  for (int iteration = 0; iteration < 200; ++iteration) {
    const double middle = 0.5 * (lower + upper);
    (f(middle) > f(x_in) ? lower : upper) = middle;
  }
  return -0.5 * (lower + upper) / x_in;
}

TEST(HuntCrossley, RestitutionOfOneImpactMatchesTheClosedForm) {
  const Robot robot = fsj_pendulum();
  SimulationRequest request = conservative_release(robot, 0.0);
  const ModesResult modes = compute_needed_modes(robot, request, modes_needed(robot, request));
  const Eigen::VectorXd q_eq = Eigen::VectorXd::Zero(1);
  const Eigen::VectorXd q_plus = prepare_scenario(robot, request, modes).setup.q_plus_rad;
  // A plate through the TCP's rest point, its normal along the chord towards q+: tilted, and the arm swinging from q+
  // meets it at q_eq, where V = V_eq, so that E before and after are the kinetic energies at the surface.
  Data data(robot.rigid);
  const Eigen::Vector3d p_eq = frame_placement<double>(robot.rigid, data, q_eq, robot.tcp_frame).translation;
  const Eigen::Vector3d p_plus = frame_placement<double>(robot.rigid, data, q_plus, robot.tcp_frame).translation;
  const Eigen::Vector3d normal = (p_plus - p_eq).normalized();
  const double ddelta_dq_m = std::abs(normal.dot(frame_jacobian<double>(robot.rigid, data, q_eq, robot.tcp_frame)
                                                     .topRows<3>().col(0)));
  const double inertia_kgm2 = crba<double>(robot.rigid, data, q_eq)(0, 0);
  // n = 1.5 (Hertz) and n = 1 with k and lambda such that both meet the plate at x_in = 0.3: the same e.
  for (const double exponent : {1.5, 1.0}) {
    SCOPED_TRACE("n = " + std::to_string(exponent));
    const double k = exponent == 1.5 ? 1e7 : 4e5;  // about 2 mm of penetration, 700 N at its deepest
    const double approach_m_s = ddelta_dq_m * std::sqrt(2.0 * 0.5 / inertia_kgm2);
    const double x_in = 0.3;
    ImpactParams plate;
    plate.oriented = true;
    plate.plane = PlatePlane{p_eq, normal};
    plate.law = ContactLaw::hunt_crossley;
    plate.hunt_crossley = HuntCrossleyParams{k, x_in * k / approach_m_s, exponent};
    request.impacts = plate;
    PreparedScenario scenario = prepare_scenario(robot, request, modes);
    const SimulationResult result = run_scenario(scenario, request, {});
    ASSERT_EQ(result.stop_reason, SimulationStopReason::completed) << result.stop_message;
    // One contact in 0.5 s (the next comes after half a period, 0.4 s later): E before it and after it.
    double contact_end_s = -1.0;
    int contacts = 0;
    for (const SimulationEvent& e : result.events) {
      contacts += e.kind == SimulationEventKind::contact_begin;
      if (e.kind == SimulationEventKind::contact_end) contact_end_s = e.t_s;
    }
    ASSERT_EQ(contacts, 1);
    ASSERT_GT(contact_end_s, 0.0);
    const double before_J = result.frames.front().energy_J;
    EXPECT_NEAR(before_J, 0.5, 1e-3);
    const double after_J = result.frames.back().energy_J;
    for (const SimulationFrame& f : result.frames) {
      EXPECT_GE(f.contact_force_N, 0.0);
      if (f.t_s > contact_end_s) {
        EXPECT_NEAR(f.energy_J, after_J, 1e-7) << "conservative after the hit";
      }
    }
    const double e_measured = std::sqrt(after_J / before_J);
    // The closed form holds for the contact alone; spring and gravity add 171 N m/rad * 2e-3 rad = 0.3 N m to the
    // contact's 700 N m (4e-4 of it), the rest is integration (E to 1e-7 J): 2e-3 leaves a margin of 5.
    EXPECT_NEAR(e_measured, hunt_crossley_restitution(x_in), 2e-3);
    RecordProperty("restitution_n" + std::to_string(static_cast<int>(10 * exponent)),
                   std::to_string(e_measured) + " (closed form " + std::to_string(hunt_crossley_restitution(x_in)) + ")");
  }
  // The closed form itself: its small-speed limit 1 - e = (2/3) x.
  EXPECT_NEAR(1.0 - hunt_crossley_restitution(1e-4), 2.0 / 3.0 * 1e-4, 1e-8);
}

TEST(HuntCrossley, TiltedPlateEqualsTheHorizontalOneRotated) {
  // Gravity and plate rotated by alpha about the joint axis (y, through the base origin) turn every solution by alpha:
  // q(t) + alpha, the same contact forces at the same times.
  const double alpha_rad = 0.3;
  const Robot robot = fsj_pendulum();
  Robot rotated = robot;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(alpha_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
  rotated.rigid.gravity_W = R * robot.rigid.gravity_W;
  for (const bool hunt_crossley : {false, true}) {
    SCOPED_TRACE(hunt_crossley ? "Hunt-Crossley" : "linear");
    SimulationRequest level = conservative_release(robot, 0.0);
    level.duration_s = 2.0;
    level.friction = {};  // the model's: the hits and the friction take energy out
    ImpactParams plate;
    plate.plate_height_m = -0.9995;  // the TCP hangs at -1 m and swings to about -0.997 m
    if (hunt_crossley) plate.law = ContactLaw::hunt_crossley;
    level.impacts = plate;
    SimulationRequest tilted = level;
    (*tilted.setup.q_eq_rad)(0) += alpha_rad;
    tilted.impacts->oriented = true;
    tilted.impacts->plane = PlatePlane{R * Eigen::Vector3d(0.0, 0.0, plate.plate_height_m), R * Eigen::Vector3d::UnitZ()};
    const SimulationResult a = simulate(robot, level, {});
    const SimulationResult b = simulate(rotated, tilted, {});
    ASSERT_EQ(a.stop_reason, SimulationStopReason::completed) << a.stop_message;
    ASSERT_EQ(b.stop_reason, SimulationStopReason::completed) << b.stop_message;
    ASSERT_EQ(a.frames.size(), b.frames.size());
    double max_force_N = 0.0;
    for (std::size_t k = 0; k < a.frames.size(); ++k) {
      // Integration at rtol 1e-10 along the same equations rounded differently.
      EXPECT_NEAR(b.frames[k].q_rad(0), a.frames[k].q_rad(0) + alpha_rad, 1e-7) << "t = " << a.frames[k].t_s;
      EXPECT_NEAR(b.frames[k].contact_force_N, a.frames[k].contact_force_N, 1e-4) << "t = " << a.frames[k].t_s;
      max_force_N = std::max(max_force_N, a.frames[k].contact_force_N);
    }
    EXPECT_GT(max_force_N, 0.1);  // the plate was hit
    ASSERT_EQ(a.events.size(), b.events.size());
    int contacts = 0;
    for (std::size_t k = 0; k < a.events.size(); ++k) {
      EXPECT_EQ(a.events[k].kind, b.events[k].kind);
      EXPECT_NEAR(a.events[k].t_s, b.events[k].t_s, 1e-8);
      contacts += a.events[k].kind == SimulationEventKind::contact_begin;
    }
    EXPECT_GE(contacts, 3);
  }
}

}  // namespace
}  // namespace nnm
