#include "engine/model/model_defaults.hpp"

#include <algorithm>
#include <cmath>

#include "engine/common/number_text.hpp"
#include "engine/model/robot.hpp"

namespace nnm {

Eigen::VectorXd default_sigma_rad(const std::vector<ElasticSpec>& elastic) {
  Eigen::VectorXd sigma(static_cast<Eigen::Index>(elastic.size()));
  for (std::size_t i = 0; i < elastic.size(); ++i) sigma[static_cast<Eigen::Index>(i)] = sigma_range(elastic[i]).lower_rad;
  return sigma;
}

Eigen::VectorXd stiffest_spring_Nm_rad(const std::vector<ElasticSpec>& elastic) {
  Eigen::VectorXd k(static_cast<Eigen::Index>(elastic.size()));
  for (std::size_t i = 0; i < elastic.size(); ++i) {
    const SigmaRange range = sigma_range(elastic[i]);
    k[static_cast<Eigen::Index>(i)] = std::max(elastic_stiffness(make_elastic_element(elastic[i], range.lower_rad), 0.0),
                                               elastic_stiffness(make_elastic_element(elastic[i], range.upper_rad), 0.0));
  }
  return k;
}

MotorPd default_motor_pd(const Robot& robot) {
  const Eigen::VectorXd k = stiffest_spring_Nm_rad(robot.elastic);
  const double unsprung_kp = k.size() > 0 && k.maxCoeff() > 0.0 ? kStiffMotorRatio * k.maxCoeff() : kUnsprungMotorKp_Nm_rad;
  MotorPd pd;
  pd.kp_Nm_rad = (kStiffMotorRatio * k.array()).max(0.0);
  for (Eigen::Index i = 0; i < k.size(); ++i)
    if (!(k[i] > 0.0)) pd.kp_Nm_rad[i] = unsprung_kp;
  pd.kd_Nms_rad = 2.0 * (pd.kp_Nm_rad.array() * robot.motor_inertia_kgm2.array()).sqrt();
  std::string kp_list, kd_list;
  for (Eigen::Index i = 0; i < k.size(); ++i) {
    kp_list += (i ? ", " : "") + number_text(pd.kp_Nm_rad[i]);
    kd_list += (i ? ", " : "") + number_text(pd.kd_Nms_rad[i]);
  }
  pd.kp_note = "[" + kp_list + "] N m/rad (" + number_text(kStiffMotorRatio) + " x each joint's stiffest spring)";
  pd.kd_note = "[" + kd_list + "] N m s/rad (2 sqrt(kp B): the motor critically damped)";
  return pd;
}

void append_soft_pd_warning(Robot& robot) {
  const Eigen::VectorXd k = stiffest_spring_Nm_rad(robot.elastic);
  std::string soft, raise;
  for (Eigen::Index i = 0; i < k.size(); ++i) {
    if (!(robot.motor_kp_Nm_rad[i] < kStiffMotorRatio * k[i])) continue;
    const std::string& joint = robot.rigid.bodies.size() > static_cast<std::size_t>(i)
                                   ? robot.rigid.bodies[i].joint_name : std::to_string(i + 1);
    soft += (soft.empty() ? "" : ", ") + joint + " " + number_text(robot.motor_kp_Nm_rad[i] / k[i]) + "x";
    raise += (raise.empty() ? "" : ", ") + joint + " " + number_text(kStiffMotorRatio * k[i]);
  }
  if (soft.empty()) return;
  robot.warnings.push_back(
      {"motor_pd.kp", "motor PD soft against the springs: kp / psi'(0) = " + soft + " (below " +
                          number_text(kStiffMotorRatio) + "x): the motors yield to the spring torque, so controllers "
                          "track energy and motor positions loosely; raise motor_pd.kp to at least " + raise +
                          " N m/rad (and kd with it)"});
}

}  // namespace nnm
