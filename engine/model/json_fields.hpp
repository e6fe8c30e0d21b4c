#pragma once
// Strict readers for the model file's JSON: each names the field (a JSON path) when the value is wrong.
#include <Eigen/Core>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace nnm::json_fields {

// The JSON document `text` (from `source`, for the message); InputError(field) when it is not JSON or holds a number
// beyond double's range (1e400), which nlohmann reports as out_of_range, not parse_error; InputError(path of the key)
// when an object repeats a key.
nlohmann::json parse_document(std::string_view text, const std::string& field, const std::string& source);

// Throws InputError(path.key) for any key of `object` not in `allowed`; and InputError(path) unless it is an object.
void require_keys_within(const nlohmann::json& object, const std::string& path, std::initializer_list<const char*> allowed);

// The member `key`, or InputError(path.key, "missing").
const nlohmann::json& member(const nlohmann::json& object, const std::string& path, const std::string& key);

// The path of an object's member: path.key, or key at the top level (path empty).
std::string join(const std::string& path, const std::string& key);
// The path of an array's i-th entry: path[i].
std::string indexed(const std::string& path, std::size_t i);

// A finite number.
double number(const nlohmann::json& value, const std::string& path);
// A whole number within int's range (3 and 3.0 alike); "must be an integer" otherwise.
int integer(const nlohmann::json& value, const std::string& path);
// A finite number > 0.
double positive_number(const nlohmann::json& value, const std::string& path);
// A string.
std::string text(const nlohmann::json& value, const std::string& path);
// An array of finite numbers (any length, or exactly `size` when size >= 0).
Eigen::VectorXd number_array(const nlohmann::json& value, const std::string& path, int size = -1);
// A number for all n entries or an array of n numbers.
Eigen::VectorXd scalar_or_array(const nlohmann::json& value, const std::string& path, int n);

}  // namespace nnm::json_fields
