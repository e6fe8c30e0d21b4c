#pragma once
// The model file's documented defaults (README "Model files") and the warning that motor gains are soft.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "engine/elastic/elastic.hpp"

namespace nnm {

struct Robot;

// A rotor of 1e-5 kg m^2 behind a 100:1 gear, reflected to the joint.
inline constexpr double kDefaultMotorInertia_kgm2 = 0.1;
inline constexpr const char* kDefaultTcpName = "tcp";
// kp at least this many times the spring's stiffness: the motor then yields < 1/10 of the link's deflection.
inline constexpr double kStiffMotorRatio = 10.0;
// kp for a joint without a spring when no joint has one (the motor then drives nothing but itself).
inline constexpr double kUnsprungMotorKp_Nm_rad = 100.0;

// sigma where none is given and no element depends on it: the lower end of each element's sigma range.
Eigen::VectorXd default_sigma_rad(const std::vector<ElasticSpec>& elastic);

// The largest psi'(0) of each joint's element over its sigma range [N m/rad] (0 for no spring).
Eigen::VectorXd stiffest_spring_Nm_rad(const std::vector<ElasticSpec>& elastic);

struct MotorPd {
  Eigen::VectorXd kp_Nm_rad, kd_Nms_rad;
  std::string kp_note, kd_note;  // how they were chosen, for the warning
};

// kp = kStiffMotorRatio x the stiffest spring of the joint (of any joint, for one without a spring), kd = 2 sqrt(kp B)
// (the motor critically damped against its own PD); needs robot.elastic and robot.motor_inertia_kgm2.
MotorPd default_motor_pd(const Robot& robot);

// Appends one warning naming each joint whose motor_pd.kp is below kStiffMotorRatio x its stiffest spring.
void append_soft_pd_warning(Robot& robot);

}  // namespace nnm
