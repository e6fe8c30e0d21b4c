#pragma once
// REST errors: one status, a stable code, a message and the offending request field (docs/api.md "Errors").
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "engine/common/errors.hpp"

namespace nnm::api {

struct ApiError {
  int status = 500;
  std::string code = "internal";
  std::string message;
  std::string field;  // JSON path of the offending field; empty = null
};

// Thrown by request handlers to answer with that error.
class ApiException : public std::runtime_error {
 public:
  explicit ApiException(ApiError error) : std::runtime_error(error.message), error_(std::move(error)) {}
  const ApiError& error() const { return error_; }

 private:
  ApiError error_;
};

// {"code", "message", "field"}: the value of the body's "error" key.
nlohmann::json error_json(const ApiError& error);

// {"error": error_json(error)}.
nlohmann::json error_body(const ApiError& error);

// An InputError from a request mapping as a REST error: unknown key 400 unknown_field, missing key 400 missing_field,
// wrong JSON type / not finite 400 wrong_type, anything else (a value the model or server does not allow) 422 out_of_range.
ApiError api_error_from_input(const InputError& error);

// 503 shutting_down: the answer to new work (a request, a job, a subscription) while the server stops.
inline ApiError shutting_down_error() { return {503, "shutting_down", "the server is shutting down", ""}; }

}  // namespace nnm::api
