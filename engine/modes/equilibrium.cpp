#include "engine/modes/equilibrium.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstring>
#include <memory>
#include <sstream>

#include "engine/common/angles.hpp"
#include "engine/common/errors.hpp"
#include "engine/dynamics/rnea.hpp"
#include "engine/modes/locked_motor_arm.hpp"

namespace nnm {
namespace {

std::string degrees(double rad) {
  std::ostringstream out;
  out.precision(4);
  out << rad * kDegPerRad << " deg";
  return out.str();
}

// Strict minimum, joint limits and deflection bounds at (q_eq, theta_0); throws InputError(field) naming the joint.
void check_equilibrium(const ElasticArm& arm, LockedMotorArm& system, const Equilibrium& eq, const std::string& field) {
  const Model& model = arm.model();
  for (int i = 0; i < arm.dof(); ++i) {
    const Body& body = model.bodies[i];
    if (eq.q_rad(i) < body.lower || eq.q_rad(i) > body.upper)
      throw InputError(field, "equilibrium q = " + degrees(eq.q_rad(i)) + " of joint '" + body.joint_name +
                                  "' is outside its limits " + degrees(body.lower) + " .. " + degrees(body.upper));
    const double phi = eq.theta_rad(i) - eq.q_rad(i);
    const DeflectionBound& bound = arm.deflection_bounds[i];
    if (phi < bound.lower_rad || phi > bound.upper_rad)
      throw InputError(field, "equilibrium deflection " + degrees(phi) + " of joint '" + body.joint_name +
                                  "' is beyond its bound " + degrees(bound.lower_rad) + " .. " +
                                  degrees(bound.upper_rad) + " (the spring cannot hold gravity there)");
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(system.potential_hessian(eq.q_rad), Eigen::EigenvaluesOnly);
  const double scale = eig.eigenvalues().cwiseAbs().maxCoeff();
  if (!(eig.eigenvalues()(0) > 1e-9 * scale))
    throw InputError(field, "the equilibrium is not a strict minimum of the potential (smallest Hessian eigenvalue " +
                                std::to_string(eig.eigenvalues()(0)) + " N m/rad): it is unstable or not isolated");
}

}  // namespace

Eigen::VectorXd minimize_potential(ConservativeSystem& system, const Eigen::VectorXd& q_start, const std::string& field) {
  const int n = system.dof();
  Eigen::VectorXd q = q_start;
  for (int iteration = 0; iteration < 200; ++iteration) {
    const Eigen::VectorXd g = system.potential_gradient(q);
    const Eigen::MatrixXd H = system.potential_hessian(q);
    const double scale = 1.0 + H.cwiseAbs().maxCoeff();
    if (g.lpNorm<Eigen::Infinity>() < 1e-11 * scale) return q;
    // Newton direction, with H shifted until positive definite (a descent direction far from the minimum).
    Eigen::VectorXd step;
    for (double shift = 0.0;; shift = shift == 0.0 ? 1e-6 * scale : 10.0 * shift) {
      const Eigen::LLT<Eigen::MatrixXd> llt(H + shift * Eigen::MatrixXd::Identity(n, n));
      if (llt.info() == Eigen::Success) {
        step = -llt.solve(g);
        break;
      }
      if (shift > 1e12 * scale) throw InputError(field, "equilibrium search failed: singular Hessian");
    }
    // Backtracking on V; close to the minimum V stalls at rounding level, then the full Newton step is taken.
    const double V0 = system.potential(q);
    const double slope = g.dot(step);
    double alpha = 1.0;
    while (alpha > 1e-10 && system.potential(q + alpha * step) > V0 + 1e-4 * alpha * slope &&
           step.lpNorm<Eigen::Infinity>() * alpha > 1e-8)
      alpha *= 0.5;
    q += alpha * step;
    if (!q.allFinite()) break;
  }
  throw InputError(field, "equilibrium search did not converge (no minimum of the potential near the start)");
}

Equilibrium equilibrium_from_motors(const ElasticArm& arm, const Eigen::VectorXd& theta0_rad, const std::string& field) {
  if (theta0_rad.size() != arm.dof()) throw InputError(field, "needs " + std::to_string(arm.dof()) + " values");
  LockedMotorArm system(std::make_shared<const ElasticArm>(arm), theta0_rad);
  Equilibrium eq;
  eq.theta_rad = theta0_rad;
  eq.q_rad = minimize_potential(system, theta0_rad, field);
  eq.potential_J = system.potential(eq.q_rad);
  check_equilibrium(arm, system, eq, field);
  return eq;
}

Equilibrium equilibrium_from_link(const ElasticArm& arm, const Eigen::VectorXd& q_eq_rad, const std::string& field) {
  if (q_eq_rad.size() != arm.dof()) throw InputError(field, "needs " + std::to_string(arm.dof()) + " values");
  Data data(arm.model());
  const Eigen::VectorXd g = gravity_torque<double>(arm.model(), data, q_eq_rad);
  Equilibrium eq;
  eq.q_rad = q_eq_rad;
  eq.theta_rad.resize(arm.dof());
  for (int i = 0; i < arm.dof(); ++i) {
    const std::string joint = arm.model().bodies[i].joint_name;
    // Without a spring the joint must be a gravity equilibrium by itself (to rounding of g).
    if (std::strcmp(elastic_type_name(arm.elements[i]), "none") == 0) {
      if (std::abs(g(i)) > 1e-9 * (1.0 + g.cwiseAbs().maxCoeff()))
        throw InputError(field, "joint '" + joint + "' has no spring, so q_eq must balance gravity by itself (g = " +
                                    std::to_string(g(i)) + " N m)");
      eq.theta_rad(i) = q_eq_rad(i);
      continue;
    }
    try {
      eq.theta_rad(i) = q_eq_rad(i) + elastic_deflection_for_torque(arm.elements[i], g(i));
    } catch (const InputError& e) {
      throw InputError(field, "the spring of joint '" + joint + "' cannot hold the gravity torque " +
                                  std::to_string(g(i)) + " N m at q_eq (" + e.reason() + ")");
    }
  }
  LockedMotorArm system(std::make_shared<const ElasticArm>(arm), eq.theta_rad);
  eq.potential_J = system.potential(eq.q_rad);
  check_equilibrium(arm, system, eq, field);
  return eq;
}

Equilibrium resolve_equilibrium(const ElasticArm& arm, const SetupRequest& setup) {
  validate_setup(arm.robot, setup);
  return setup.q_eq_rad ? equilibrium_from_link(arm, *setup.q_eq_rad, "q_eq_deg")
                        : equilibrium_from_motors(arm, *setup.theta_rad, "theta_deg");
}

Equilibrium checked_equilibrium(const Robot& robot, const SetupRequest& setup) {
  return resolve_equilibrium(make_elastic_arm(robot, setup.sigma_rad), setup);
}

}  // namespace nnm
