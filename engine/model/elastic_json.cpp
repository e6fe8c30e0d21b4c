#include "engine/model/elastic_json.hpp"

#include <nlohmann/json.hpp>

#include "engine/common/errors.hpp"
#include "engine/model/json_fields.hpp"
#include "engine/model/per_joint.hpp"

namespace nnm {
namespace {

namespace jf = json_fields;
using nlohmann::json;

const json& array(const json& value, const std::string& path) {
  if (!value.is_array()) throw InputError(path, "must be an array");
  return value;
}

double number_member(const json& object, const std::string& path, const char* key) {
  return jf::number(jf::member(object, path, key), jf::join(path, key));
}

// The joint a shared element is read for; nullptr joints: the element is one joint's own, its numbers plain.
struct JointSlot {
  const std::vector<std::string>* joints = nullptr;
  int index = 0;
};

// A scalar parameter, which a shared element may give per joint.
double parameter(const json& object, const std::string& path, const char* key, const JointSlot& slot) {
  if (!slot.joints) return number_member(object, path, key);
  std::string entry_path;
  const json& entry = per_joint_entry(jf::member(object, path, key), jf::join(path, key), *slot.joints, slot.index, entry_path);
  return jf::number(entry, entry_path);
}

TableRow parse_row(const json& j, const std::string& path) {
  jf::require_keys_within(j, path, {"sigma_deg", "points"});
  TableRow row;
  row.sigma_deg = number_member(j, path, "sigma_deg");
  const std::string points_path = jf::join(path, "points");
  const json& points = array(jf::member(j, path, "points"), points_path);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::VectorXd point = jf::number_array(points[i], jf::indexed(points_path, i), 2);
    row.points.push_back({point[0], point[1]});
  }
  return row;
}

ElasticSpec parse_parameters(const json& j, const std::string& path, const std::string& type, const JointSlot& slot) {
  if (type == "linear") {
    jf::require_keys_within(j, path, {"type", "k"});
    return LinearSpring{parameter(j, path, "k", slot)};
  }
  if (type == "fsj") {
    jf::require_keys_within(j, path, {"type", "R", "a", "x00", "x0_max", "x_max", "sigma_max_deg"});
    const auto get = [&](const char* key) { return parameter(j, path, key, slot); };
    return FloatingSpringJoint{get("R"), get("a"), get("x00"), get("x0_max"), get("x_max"), get("sigma_max_deg")};
  }
  if (type == "table") {
    jf::require_keys_within(j, path, {"type", "rows"});
    const std::string rows_path = jf::join(path, "rows");
    const json& rows = array(jf::member(j, path, "rows"), rows_path);
    TableSpring table;
    for (std::size_t i = 0; i < rows.size(); ++i) table.rows.push_back(parse_row(rows[i], jf::indexed(rows_path, i)));
    return table;
  }
  if (type == "polynomial") {
    jf::require_keys_within(j, path, {"type", "coefficients", "range"});
    const Eigen::VectorXd coefficients =
        jf::number_array(jf::member(j, path, "coefficients"), jf::join(path, "coefficients"));
    const Eigen::VectorXd range = jf::number_array(jf::member(j, path, "range"), jf::join(path, "range"), 2);
    return PolynomialSpring{{coefficients.begin(), coefficients.end()}, range[0], range[1]};
  }
  if (type == "none") {
    jf::require_keys_within(j, path, {"type"});
    return NoSpring{};
  }
  throw InputError(jf::join(path, "type"),
                   "unknown elastic element type '" + type + "' (known: linear, fsj, table, polynomial, none)");
}

ElasticSpec parse_spec(const json& j, const std::string& field, const JointSlot& slot) {
  if (!j.is_object()) throw InputError(field, "must be a JSON object");
  const std::string type = jf::text(jf::member(j, field, "type"), jf::join(field, "type"));
  ElasticSpec spec = parse_parameters(j, field, type, slot);
  validate_elastic_spec(spec, field);
  return spec;
}

}  // namespace

ElasticSpec parse_elastic_spec(const json& j, const std::string& field) { return parse_spec(j, field, JointSlot{}); }

ElasticSpec parse_elastic_spec_for_joint(const json& j, const std::string& field, const std::vector<std::string>& joints,
                                         int index) {
  return parse_spec(j, field, JointSlot{&joints, index});
}

}  // namespace nnm
