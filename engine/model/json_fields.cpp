#include "engine/model/json_fields.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "engine/common/errors.hpp"
#include "engine/model/json_unique_keys.hpp"

namespace nnm::json_fields {

nlohmann::json parse_document(std::string_view text, const std::string& field, const std::string& source) {
  try {
    return parse_json_unique_keys(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(field, source + " is not valid JSON: " + e.what());
  }
}
void require_keys_within(const nlohmann::json& object, const std::string& path, std::initializer_list<const char*> allowed) {
  if (!object.is_object()) throw InputError(path, "must be a JSON object");
  for (const auto& item : object.items()) {
    const bool known = std::any_of(allowed.begin(), allowed.end(), [&](const char* k) { return item.key() == k; });
    if (!known) {
      std::string list;
      for (const char* k : allowed) list += (list.empty() ? "" : ", ") + std::string(k);
      throw InputError(join(path, item.key()), "unknown key (known: " + list + ")");
    }
  }
}

const nlohmann::json& member(const nlohmann::json& object, const std::string& path, const std::string& key) {
  const auto found = object.find(key);
  if (found == object.end()) throw InputError(join(path, key), "missing");
  return *found;
}

double number(const nlohmann::json& value, const std::string& path) {
  if (!value.is_number()) throw InputError(path, "must be a number");
  const double x = value.get<double>();
  if (!std::isfinite(x)) throw InputError(path, "must be finite");
  return x;
}

int integer(const nlohmann::json& value, const std::string& path) {
  constexpr double kLowest = std::numeric_limits<int>::min(), kHighest = std::numeric_limits<int>::max();
  const double x = value.is_number() ? value.get<double>() : 0.5;
  if (!(std::floor(x) == x && x >= kLowest && x <= kHighest))
    throw InputError(path, "must be an integer (" + std::to_string(std::numeric_limits<int>::min()) + " .. " +
                               std::to_string(std::numeric_limits<int>::max()) + ")");
  return static_cast<int>(x);
}

double positive_number(const nlohmann::json& value, const std::string& path) {
  const double x = number(value, path);
  if (!(x > 0.0)) throw InputError(path, "must be positive");
  return x;
}

std::string text(const nlohmann::json& value, const std::string& path) {
  if (!value.is_string()) throw InputError(path, "must be a string");
  return value.get<std::string>();
}

Eigen::VectorXd number_array(const nlohmann::json& value, const std::string& path, int size) {
  if (!value.is_array()) throw InputError(path, "must be an array of numbers");
  if (size >= 0 && static_cast<int>(value.size()) != size)
    throw InputError(path, "must have " + std::to_string(size) + " entries, has " + std::to_string(value.size()));
  Eigen::VectorXd out(value.size());
  for (std::size_t i = 0; i < value.size(); ++i) out[i] = number(value[i], indexed(path, i));
  return out;
}

Eigen::VectorXd scalar_or_array(const nlohmann::json& value, const std::string& path, int n) {
  if (value.is_number()) return Eigen::VectorXd::Constant(n, number(value, path));
  if (value.is_array()) return number_array(value, path, n);
  throw InputError(path, "must be a number or an array of " + std::to_string(n) + " numbers");
}

std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

std::string indexed(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

}  // namespace nnm::json_fields
