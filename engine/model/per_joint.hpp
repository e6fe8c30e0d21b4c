#pragma once
// Per-joint values of the model file: one number for all joints, an array of one per joint, or an object mapping
// joint names (and optionally "default") to numbers.
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace nnm {

// The entry of `value` (at `path`) for joints[index]: value itself when it is not an array or object, value[index],
// value[name] or value["default"]. Sets entry_path to its path ("k[2]", "k.joint_3", "k.default"). InputError for an
// array of the wrong length, or an object with an unknown key or without this joint and no "default".
const nlohmann::json& per_joint_entry(const nlohmann::json& value, const std::string& path,
                                      const std::vector<std::string>& joints, int index, std::string& entry_path);

enum class Bound { any, non_negative, positive };

// One finite number per joint, each within `bound` (InputError naming the entry: "motor_pd.kp[3]: must be positive").
Eigen::VectorXd per_joint_numbers(const nlohmann::json& value, const std::string& path,
                                  const std::vector<std::string>& joints, Bound bound = Bound::any);

}  // namespace nnm
