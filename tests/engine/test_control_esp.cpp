// The ESP law (physics.md 3.6) against independent derivations: the closed form for a linear-spring pendulum, the
// ESP target dynamics of the motor coordinate for an FSJ pendulum (evaluated forward with a hand-written FSJ), and
// tau_c on the David-like arm against M, C, g of engine/dynamics with its time derivatives against five-point
// differences along a polynomial motion; the link jets' written-out passes against the generic RNEA in jets.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "engine/control/esp_law.hpp"
#include "engine/control/link_jets.hpp"
#include "engine/dynamics/coriolis.hpp"
#include "engine/dynamics/crba.hpp"
#include "engine/dynamics/rnea.hpp"
#include "support/fixtures.hpp"

namespace nnm {
namespace {

// tests/fixtures/pendulum.urdf (I_o = 0.32 kg m^2, m g d = 1.2 * 9.81 * 0.5 N m) with the given elastic element.
Robot pendulum_with_spring(const std::string& elastic_json) {
  const std::filesystem::path dir = test::process_scratch_dir("control_esp");
  const std::filesystem::path model = dir / "elastic_pendulum.json";
  std::ofstream(model) << R"({"name": "elastic pendulum", "urdf": ")"
                       << (test::source_dir() / "tests" / "fixtures" / "pendulum.urdf").string()
                       << R"(", "joints": ["swing"], "elastic": {"default": )" << elastic_json
                       << R"(}, "sigma_deg": 5, "motor_inertia": 0.1, "friction": {"motor": 0.2, "link": 0.05},
                           "motor_pd": {"kp": 100, "kd": 1}, "tcp": {"name": "tip", "link": "rod", "xyz": [0, 0, -1]}})";
  return load_robot(model);
}

constexpr double kInertia = 0.32;                 // I_o of the pendulum [kg m^2]
constexpr double kGravityTorque = 1.2 * 9.81 * 0.5;  // m g d [N m]; g(q) = m g d sin q
const EspGains kGains{2.0, 50.0, 3.0, true};

struct PendulumState {
  double q = 0.3, qd = -0.7, theta = 0.42, thetad = 0.2;
};
// Desired q_d .. q_d'''' (arbitrary, not a solution of anything).
Eigen::MatrixXd desired_row() {
  Eigen::MatrixXd d(1, 5);
  d << 0.25, 0.4, -1.1, 0.9, 3.0;
  return d;
}

// The links' stage in jets at c's (q, q', q''), which the closed loop sets before a law that needs the link jerk runs.
void set_link_jets(ControlContext<double>& c, LinkJets& jets) {
  Eigen::VectorX<TimeJet2> q(c.q.size());
  for (Eigen::Index i = 0; i < q.size(); ++i) q(i) = TimeJet2(c.q(i), c.qd(i), c.qdd(i));
  jets.set_position(q);
  c.link_jets = &jets;
}

ControlContext<double> pendulum_context(const PendulumState& s, double psi, double qdd, double qddd, LinkJets& jets) {
  ControlContext<double> c(1);
  c.q << s.q;
  c.qd << s.qd;
  c.theta << s.theta;
  c.thetad << s.thetad;
  c.psi_Nm << psi;
  c.qdd << qdd;
  c.qddd << qddd;
  set_link_jets(c, jets);
  return c;
}

TEST(EspLaw, LinearSpringPendulumMatchesTheClosedForm) {
  const Robot robot = pendulum_with_spring(R"({"type": "linear", "k": 30})");
  const ElasticArm arm = make_elastic_arm(robot, robot.sigma_default_rad);
  const double k = 30.0, B = 0.1, D_m = 0.2, D_l = 0.05;
  EspLaw law(EspModel{&arm, Eigen::VectorXd::Constant(1, B), Eigen::VectorXd::Constant(1, D_m),
                      Eigen::VectorXd::Constant(1, D_l)},
             kGains);
  const PendulumState s;
  const Eigen::MatrixXd r = desired_row();
  // The plant: I q'' = k (theta - q) - D_l q' - m g d sin q, and its time derivative for q'''.
  const double qdd = (k * (s.theta - s.q) - D_l * s.qd - kGravityTorque * std::sin(s.q)) / kInertia;
  const double qddd = (k * (s.thetad - s.qd) - D_l * qdd - kGravityTorque * std::cos(s.q) * s.qd) / kInertia;
  LinkJets jets(arm.model());
  const Eigen::VectorXd u = law.input(pendulum_context(s, k * (s.theta - s.q), qdd, qddd, jets), r);

  const double D = kGains.link_damping_Nms_rad;
  const double tau_c = kGravityTorque * std::sin(s.q) + kInertia * r(0, 2) - D * (s.qd - r(0, 1)) + D_l * s.qd;
  const double tau_c_d1 =
      kGravityTorque * std::cos(s.q) * s.qd + kInertia * r(0, 3) - D * (qdd - r(0, 2)) + D_l * qdd;
  const double tau_c_d2 = kGravityTorque * (std::cos(s.q) * qdd - std::sin(s.q) * s.qd * s.qd) +
                          kInertia * r(0, 4) - D * (qddd - r(0, 3)) + D_l * qddd;
  // Linear springs: xi = tau_c / k, eta = theta - xi, and u is explicit.
  const double eta_error = s.theta - tau_c / k - r(0, 0);
  const double eta_error_d1 = s.thetad - tau_c_d1 / k - r(0, 1);
  const double expected = tau_c + B * r(0, 2) - kGains.motor_stiffness_Nm_rad * eta_error -
                          kGains.motor_damping_Nms_rad * eta_error_d1 + B * tau_c_d2 / k + D_m * s.thetad;
  // Same arithmetic up to rounding (terms of size 10 N m).
  EXPECT_NEAR(u(0), expected, 1e-12 * 50.0);
  EXPECT_NEAR(law.compensation_jet()(0, 0), tau_c, 1e-13 * 10.0);
  EXPECT_NEAR(law.compensation_jet()(0, 1), tau_c_d1, 1e-13 * 50.0);
  EXPECT_NEAR(law.compensation_jet()(0, 2), tau_c_d2, 1e-12 * 100.0);
}

// The FSJ of the David-like arm at sigma = 5 deg, written out: psi = R a x0 phi + R a^2 phi^3 / 2.
struct HandFsj {
  double R = 2.52e6, a = 0.05, x0 = 0.317e-3 + (1.624e-3 - 0.317e-3) * 0.5;
  double psi(double phi) const { return R * a * x0 * phi + 0.5 * R * a * a * phi * phi * phi; }
  double stiffness(double phi) const { return R * a * x0 + 1.5 * R * a * a * phi * phi; }
  double curvature(double phi) const { return 3.0 * R * a * a * phi; }
  double inverse(double tau) const {
    double phi = tau / stiffness(0.0);
    for (int i = 0; i < 50; ++i) phi -= (psi(phi) - tau) / stiffness(phi);
    return phi;
  }
};

TEST(EspLaw, FsjPendulumMotorCoordinateFollowsTheTargetDynamics) {
  const Robot robot = pendulum_with_spring(R"({"type": "fsj", "R": 2.52e6, "a": 0.05, "x00": 0.317e-3,
                                               "x0_max": 1.624e-3, "x_max": 2.031e-3, "sigma_max_deg": 10})");
  const ElasticArm arm = make_elastic_arm(robot, robot.sigma_default_rad);
  const double B = 0.1, D_m = 0.2, D_l = 0.05;
  EspLaw law(EspModel{&arm, Eigen::VectorXd::Constant(1, B), Eigen::VectorXd::Constant(1, D_m),
                      Eigen::VectorXd::Constant(1, D_l)},
             kGains);
  const HandFsj fsj;
  const PendulumState s;
  const Eigen::MatrixXd r = desired_row();
  const double phi = s.theta - s.q, phi_d1 = s.thetad - s.qd;
  const double qdd = (fsj.psi(phi) - D_l * s.qd - kGravityTorque * std::sin(s.q)) / kInertia;
  const double qddd = (fsj.stiffness(phi) * phi_d1 - D_l * qdd - kGravityTorque * std::cos(s.q) * s.qd) / kInertia;
  LinkJets jets(arm.model());
  const double u = law.input(pendulum_context(s, fsj.psi(phi), qdd, qddd, jets), r)(0);
  const Eigen::MatrixXd tau_c = law.compensation_jet();

  // Forward: the motor moves by (2) under u; eta = q + psi^-1(psi(phi) - tau_c) and its derivatives by the chain rule.
  const double thetadd = (u - D_m * s.thetad - fsj.psi(phi)) / B;
  const double phi_d2 = thetadd - qdd;
  const double w = fsj.psi(phi) - tau_c(0, 0);
  const double w_d1 = fsj.stiffness(phi) * phi_d1 - tau_c(0, 1);
  const double w_d2 = fsj.curvature(phi) * phi_d1 * phi_d1 + fsj.stiffness(phi) * phi_d2 - tau_c(0, 2);
  const double e = fsj.inverse(w);
  const double e_d1 = w_d1 / fsj.stiffness(e);
  const double e_d2 = (w_d2 - fsj.curvature(e) * e_d1 * e_d1) / fsj.stiffness(e);
  const double eta_error = s.q + e - r(0, 0), eta_error_d1 = s.qd + e_d1 - r(0, 1), eta_error_d2 = qdd + e_d2 - r(0, 2);
  // B eta~'' + psi(eta~ - q~) = -K_theta eta~ - D_theta eta~', with eta~ - q~ = eta - q = e.
  const double residual = B * eta_error_d2 + fsj.psi(e) + kGains.motor_stiffness_Nm_rad * eta_error +
                          kGains.motor_damping_Nms_rad * eta_error_d1;
  // Terms of size up to |u| ~ 10 N m, evaluated twice in different orders: 1e-9 relative.
  EXPECT_NEAR(residual, 0.0, 1e-9 * std::max(1.0, std::abs(u)));
}

TEST(EspLaw, DavidArmCompensationTorqueAndItsTimeDerivatives) {
  const Robot robot = load_robot(test::david_dir() / "david_arm.json");
  const ElasticArm arm = make_elastic_arm(robot, robot.sigma_default_rad);
  const int n = 4;
  const Eigen::VectorXd D_l = Eigen::VectorXd::Constant(n, 0.1);
  EspLaw law(EspModel{&arm, robot.motor_inertia_kgm2, robot.motor_friction_Nms_rad, D_l}, kGains);
  // A polynomial motion q(t) and reference q_d(t); tau_c(t) at t = 0 and its derivatives.
  Eigen::VectorXd q0(n), q1(n), q2(n), q3(n), d0(n), d1(n), d2(n), d3(n), d4(n);
  q0 << -0.5, 0.2, -0.15, 1.7;
  q1 << 0.8, -0.4, 0.3, -1.2;
  q2 << -2.0, 1.5, 0.7, 3.0;
  q3 << 5.0, -3.0, 2.0, -4.0;
  d0 << -0.45, 0.25, -0.2, 1.75;
  d1 << 0.6, -0.5, 0.2, -1.0;
  d2 << -1.5, 1.0, 0.5, 2.5;
  d3 << 4.0, -2.0, 1.0, -3.0;
  d4 << 10.0, 8.0, -6.0, 12.0;
  LinkJets jets(arm.model());
  const auto tau_c_at = [&](double t, Eigen::MatrixXd* jet) {
    ControlContext<double> c(n);
    c.q = q0 + q1 * t + q2 * t * t / 2 + q3 * t * t * t / 6;
    c.qd = q1 + q2 * t + q3 * t * t / 2;
    c.qdd = q2 + q3 * t;
    c.qddd = q3;
    c.theta = c.q;
    c.thetad = c.qd;
    c.psi_Nm.setZero();
    set_link_jets(c, jets);
    Eigen::MatrixXd r(n, 5);
    r.col(0) = d0 + d1 * t + d2 * t * t / 2 + d3 * t * t * t / 6 + d4 * t * t * t * t / 24;
    r.col(1) = d1 + d2 * t + d3 * t * t / 2 + d4 * t * t * t / 6;
    r.col(2) = d2 + d3 * t + d4 * t * t / 2;
    r.col(3) = d3 + d4 * t;
    r.col(4) = d4;
    law.input(c, r);
    if (jet) *jet = law.compensation_jet();
    return Eigen::VectorXd(law.compensation_jet().col(0));
  };
  Eigen::MatrixXd jet;
  tau_c_at(0.0, &jet);
  // Value: M a_d + C(q, q') v_d + g - D (q' - v_d) + D_l q' from CRBA, the Coriolis matrix and gravity.
  Data data(arm.model());
  const Eigen::MatrixXd M = crba<double>(arm.model(), data, q0);
  const Eigen::MatrixXd C = coriolis_matrix<double>(arm.model(), data, q0, q1);
  const Eigen::VectorXd g = gravity_torque<double>(arm.model(), data, q0);
  const Eigen::VectorXd expected =
      M * d2 + C * d1 + g - kGains.link_damping_Nms_rad * (q1 - d1) + D_l.cwiseProduct(q1);
  EXPECT_LT((jet.col(0) - expected).norm(), 1e-11 * expected.norm()) << jet.col(0).transpose() << "\n"
                                                                      << expected.transpose();
  // Derivatives: five-point stencils, truncation h^4 |f^(5)| / 30 and rounding eps |f| / h^k with h = 1e-3.
  const double h = 1e-3;
  const Eigen::VectorXd fm2 = tau_c_at(-2 * h, nullptr), fm1 = tau_c_at(-h, nullptr), f0 = tau_c_at(0.0, nullptr),
                        fp1 = tau_c_at(h, nullptr), fp2 = tau_c_at(2 * h, nullptr);
  const Eigen::VectorXd first = (fm2 - 8 * fm1 + 8 * fp1 - fp2) / (12 * h);
  const Eigen::VectorXd second = (-fm2 + 16 * fm1 - 30 * f0 + 16 * fp1 - fp2) / (12 * h * h);
  EXPECT_LT((jet.col(1) - first).norm(), 1e-7 * jet.col(1).norm());
  EXPECT_LT((jet.col(2) - second).norm(), 1e-5 * jet.col(2).norm());
}

// Jets of c (n x 3: x, x', x'') as a vector of TimeJet2.
Eigen::VectorX<TimeJet2> jets_of(const Eigen::MatrixXd& c) {
  Eigen::VectorX<TimeJet2> jets(c.rows());
  for (Eigen::Index i = 0; i < c.rows(); ++i) jets(i) = TimeJet2(c(i, 0), c(i, 1), c(i, 2));
  return jets;
}

// The largest difference of a and b over all entries and orders 0 .. orders - 1, relative to the largest entry of scale.
double relative_difference(const Eigen::VectorX<TimeJet2>& a, const Eigen::VectorX<TimeJet2>& b,
                           const Eigen::VectorX<TimeJet2>& scale, int orders = 3) {
  const auto order = [](const TimeJet2& jet, int k) { return k == 0 ? jet.x : k == 1 ? jet.x_d1 : jet.x_d2; };
  double difference = 0.0, size = 0.0;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    for (int k = 0; k < orders; ++k) {
      difference = std::max(difference, std::abs(order(a(i), k) - order(b(i), k)));
      size = std::max(size, std::abs(order(scale(i), k)));
    }
  return difference / size;
}

TEST(LinkJets, WrittenOutPassesMatchTheGenericRneaInJets) {
  const Robot robot = load_robot(test::david_dir() / "david_arm.json");
  const ElasticArm arm = make_elastic_arm(robot, robot.sigma_default_rad);
  const Model& model = arm.model();
  const int n = model.dof();
  Eigen::MatrixXd q(n, 3), v(n, 3), w(n, 3), a(n, 3);
  q << -0.5, 0.8, -2.0, 0.2, -0.4, 1.5, -0.15, 0.3, 0.7, 1.7, -1.2, 3.0;
  v << 0.8, -2.0, 5.0, -0.4, 1.5, -3.0, 0.3, 0.7, 2.0, -1.2, 3.0, -4.0;
  w << 0.6, -1.5, 4.0, -0.5, 1.0, -2.0, 0.2, 0.5, 1.0, -1.0, 2.5, -3.0;
  a << -1.5, 4.0, 10.0, 1.0, -2.0, 8.0, 0.5, 1.0, -6.0, 2.5, -3.0, 12.0;
  const Eigen::VectorX<TimeJet2> q_jet = jets_of(q), v_jet = jets_of(v), w_jet = jets_of(w), a_jet = jets_of(a);
  const Eigen::VectorX<TimeJet2> zero = Eigen::VectorX<TimeJet2>::Zero(n);
  LinkJets jets(model);
  jets.set_position(q_jet);
  DataTpl<TimeJet2> data(model);
  // Both evaluate the same sums of ~100 products of O(10) terms in double in different orders: differences are
  // rounding, ~1e-15 of the largest entry; 1e-13 leaves a factor ~100 (a wrong term would show at O(1)).
  const Eigen::VectorX<TimeJet2> expected_rnea = rnea<TimeJet2>(model, data, q_jet, v_jet, a_jet);
  // The link jerk's pass computes x and x' only (x'' NaN).
  const Eigen::VectorX<TimeJet2> first_order = jets.rnea(v_jet, a_jet);
  EXPECT_LT(relative_difference(first_order, expected_rnea, expected_rnea, 2), 1e-13);
  EXPECT_TRUE(std::isnan(first_order(0).x_d2));
  // Polarization: B(v, w) = (C(q, v + w)(v + w) - C(q, v - w)(v - w)) / 4, so M a + B(v, w) + g from three passes.
  const Eigen::VectorX<TimeJet2> plus = rnea<TimeJet2>(model, data, q_jet, v_jet + w_jet, zero);
  const Eigen::VectorX<TimeJet2> minus = rnea<TimeJet2>(model, data, q_jet, v_jet - w_jet, zero);
  const Eigen::VectorX<TimeJet2> bilinear = rnea<TimeJet2>(model, data, q_jet, zero, a_jet) + (plus - minus) * TimeJet2(0.25);
  EXPECT_LT(relative_difference(jets.bilinear_rnea(v_jet, w_jet, a_jet), bilinear, plus), 1e-13);
}

}  // namespace
}  // namespace nnm
