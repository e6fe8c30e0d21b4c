#pragma once
// JSON of `nnm inspect`: a robot summary, radians and SI.
#include <nlohmann/json.hpp>

#include "engine/inspect/robot_summary.hpp"

namespace nnm::api {

nlohmann::json robot_summary_to_json(const Robot& robot, const RobotSummary& summary);

// Rows of an Eigen matrix as nested JSON arrays.
nlohmann::json matrix_to_json(const Eigen::MatrixXd& matrix);

}  // namespace nnm::api
