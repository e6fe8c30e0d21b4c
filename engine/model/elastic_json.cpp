#include "engine/model/elastic_json.hpp"

#include <nlohmann/json.hpp>

#include "engine/common/errors.hpp"
#include "engine/model/json_fields.hpp"

namespace nnm {
namespace {

namespace jf = json_fields;
using nlohmann::json;

std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }
std::string indexed(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

const json& array(const json& value, const std::string& path) {
  if (!value.is_array()) throw InputError(path, "must be an array");
  return value;
}

double number_member(const json& object, const std::string& path, const char* key) {
  return jf::number(jf::member(object, path, key), join(path, key));
}

TableRow parse_row(const json& j, const std::string& path) {
  jf::require_keys_within(j, path, {"sigma_deg", "points"});
  TableRow row;
  row.sigma_deg = number_member(j, path, "sigma_deg");
  const std::string points_path = join(path, "points");
  const json& points = array(jf::member(j, path, "points"), points_path);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::VectorXd point = jf::number_array(points[i], indexed(points_path, i), 2);
    row.points.push_back({point[0], point[1]});
  }
  return row;
}

ElasticSpec parse_parameters(const json& j, const std::string& path, const std::string& type) {
  if (type == "linear") {
    jf::require_keys_within(j, path, {"type", "k"});
    return LinearSpring{number_member(j, path, "k")};
  }
  if (type == "fsj") {
    jf::require_keys_within(j, path, {"type", "R", "a", "x00", "x0_max", "x_max", "sigma_max_deg"});
    const auto get = [&](const char* key) { return number_member(j, path, key); };
    return FloatingSpringJoint{get("R"), get("a"), get("x00"), get("x0_max"), get("x_max"), get("sigma_max_deg")};
  }
  if (type == "table") {
    jf::require_keys_within(j, path, {"type", "rows"});
    const std::string rows_path = join(path, "rows");
    const json& rows = array(jf::member(j, path, "rows"), rows_path);
    TableSpring table;
    for (std::size_t i = 0; i < rows.size(); ++i) table.rows.push_back(parse_row(rows[i], indexed(rows_path, i)));
    return table;
  }
  if (type == "polynomial") {
    jf::require_keys_within(j, path, {"type", "coefficients", "range"});
    const Eigen::VectorXd coefficients =
        jf::number_array(jf::member(j, path, "coefficients"), join(path, "coefficients"));
    const Eigen::VectorXd range = jf::number_array(jf::member(j, path, "range"), join(path, "range"), 2);
    return PolynomialSpring{{coefficients.begin(), coefficients.end()}, range[0], range[1]};
  }
  if (type == "none") {
    jf::require_keys_within(j, path, {"type"});
    return NoSpring{};
  }
  throw InputError(join(path, "type"),
                   "unknown elastic element type '" + type + "' (known: linear, fsj, table, polynomial, none)");
}

}  // namespace

ElasticSpec parse_elastic_spec(const json& j, const std::string& field) {
  if (!j.is_object()) throw InputError(field, "must be a JSON object");
  const std::string type = jf::text(jf::member(j, field, "type"), join(field, "type"));
  ElasticSpec spec = parse_parameters(j, field, type);
  validate_elastic_spec(spec, field);
  return spec;
}

}  // namespace nnm
