#pragma once
// GET /api/models/{id}: what the dashboard needs to draw and drive a robot (docs/api.md "Model").
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "engine/model/robot.hpp"

namespace nnm::api {

// The URL a mesh visual is served at, or nullopt when it is not served (then "mesh_url" is null).
using MeshUrl = std::function<std::optional<std::string>(const Visual& visual)>;

// `warnings` become "warnings": [{"field", "message"}] (the robot's own, its simulation defaults, its presets').
nlohmann::json model_json(const Robot& robot, const std::string& id, const MeshUrl& mesh_url,
                          const std::vector<InputWarning>& warnings);

// [{"field": ..., "message": ...}, ...].
nlohmann::json warnings_json(const std::vector<InputWarning>& warnings);

// {"xyz": [x, y, z], "quat_xyzw": [x, y, z, w]}.
nlohmann::json pose_json(const Eigen::Isometry3d& X);

}  // namespace nnm::api
