#include "engine/model/per_joint.hpp"

#include <algorithm>

#include "engine/common/errors.hpp"
#include "engine/model/json_fields.hpp"

namespace nnm {
namespace {

void check_map_keys(const nlohmann::json& map, const std::string& path, const std::vector<std::string>& joints) {
  for (const auto& item : map.items())
    if (item.key() != "default" && std::find(joints.begin(), joints.end(), item.key()) == joints.end())
      throw InputError(path + "." + item.key(), "not 'default' and not one of the model's joints");
}

void check_bound(double x, Bound bound, const std::string& path) {
  switch (bound) {
    case Bound::any: return;
    case Bound::non_negative:
      if (x < 0.0) throw InputError(path, "must not be negative");
      return;
    case Bound::positive:
      if (!(x > 0.0)) throw InputError(path, "must be positive");
      return;
  }
}

}  // namespace

const nlohmann::json& per_joint_entry(const nlohmann::json& value, const std::string& path,
                                      const std::vector<std::string>& joints, int index, std::string& entry_path) {
  const std::string& joint = joints.at(index);
  if (value.is_array()) {
    if (value.size() != joints.size())
      throw InputError(path, "must have " + std::to_string(joints.size()) + " entries (one per joint), has " +
                                 std::to_string(value.size()));
    entry_path = json_fields::indexed(path, static_cast<std::size_t>(index));
    return value[index];
  }
  if (value.is_object()) {
    check_map_keys(value, path, joints);
    const char* key = value.contains(joint) ? joint.c_str() : "default";
    if (!value.contains(key)) throw InputError(path + "." + joint, "missing (and no 'default')");
    entry_path = path + "." + key;
    return value[key];
  }
  entry_path = path;
  return value;
}

Eigen::VectorXd per_joint_numbers(const nlohmann::json& value, const std::string& path,
                                  const std::vector<std::string>& joints, Bound bound) {
  if (!value.is_number() && !value.is_array() && !value.is_object())
    throw InputError(path, "must be a number, an array of one per joint or an object joint name -> number");
  Eigen::VectorXd out(static_cast<Eigen::Index>(joints.size()));
  for (std::size_t i = 0; i < joints.size(); ++i) {
    std::string entry_path;
    const nlohmann::json& entry = per_joint_entry(value, path, joints, static_cast<int>(i), entry_path);
    out[static_cast<Eigen::Index>(i)] = json_fields::number(entry, entry_path);
    check_bound(out[static_cast<Eigen::Index>(i)], bound, entry_path);
  }
  return out;
}

}  // namespace nnm
