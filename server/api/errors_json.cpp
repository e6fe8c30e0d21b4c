#include "server/api/errors_json.hpp"

namespace nnm::api {
namespace {

// The request mappings word type errors as the strict readers of engine/model/json_fields do.
bool is_type_error(const std::string& reason) {
  static const char* const kTypeReasons[] = {"must be a number", "must be finite", "must be a string", "must be an array",
                                             "must be a JSON object", "must be an object", "must be a boolean",
                                             "must be an integer", "must be a non-empty array"};
  for (const char* prefix : kTypeReasons)
    if (reason.rfind(prefix, 0) == 0) return true;
  return false;
}

}  // namespace

nlohmann::json error_json(const ApiError& error) {
  return {{"code", error.code},
          {"message", error.message},
          {"field", error.field.empty() ? nlohmann::json(nullptr) : nlohmann::json(error.field)}};
}

nlohmann::json error_body(const ApiError& error) { return {{"error", error_json(error)}}; }

ApiError api_error_from_input(const InputError& error) {
  const std::string& reason = error.reason();
  if (reason.rfind("unknown key", 0) == 0 || reason.rfind("unknown field", 0) == 0)
    return {400, "unknown_field", error.message(), error.field()};
  if (reason == "missing" || reason.rfind("missing", 0) == 0 || reason.rfind("is required", 0) == 0)
    return {400, "missing_field", error.message(), error.field()};
  if (is_type_error(reason)) return {400, "wrong_type", error.message(), error.field()};
  return {422, "out_of_range", error.message(), error.field()};
}

}  // namespace nnm::api
