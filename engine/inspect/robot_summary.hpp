#pragma once
// What `nnm inspect` reports of a robot at one configuration: the quantities a user checks a new model with.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "engine/model/robot.hpp"

namespace nnm {

struct ElasticSummary {
  std::string joint;
  std::string type;
  double sigma_rad = 0.0;
  double stiffness_at_zero_Nm_rad = 0.0;   // psi'(0)
  double deflection_bound_rad = 0.0;       // phi_max (symmetric bound; +inf when unbounded)
};

struct RobotSummary {
  Eigen::MatrixXd M;                       // M(q) [kg m^2]
  Eigen::VectorXd g;                       // g(q) [N m]
  Eigen::VectorXd h;                       // C(q, q') q' + g(q) [N m]
  Eigen::Vector3d p_WTcp = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_WTcp = Eigen::Matrix3d::Identity();
  double gravity_potential_J = 0.0;        // V_g(q) = -sum m_i g0^T p_com,i
  double total_mass_kg = 0.0;
  std::vector<ElasticSummary> elastic;
};

// Evaluates the summary at (q, q') with the elastic elements at sigma; throws InputError on wrong sizes.
RobotSummary summarize_robot(const Robot& robot, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                             const Eigen::VectorXd& sigma_rad);

}  // namespace nnm
