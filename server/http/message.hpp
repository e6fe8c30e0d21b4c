#pragma once
// HTTP request and response types of the server and builders for its JSON, error and file answers.
#include <boost/beast/http/message.hpp>
#include <boost/beast/http/string_body.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "server/api/errors_json.hpp"

namespace nnm::http {

using Request = boost::beast::http::request<boost::beast::http::string_body>;
using Response = boost::beast::http::response<boost::beast::http::string_body>;
using Status = boost::beast::http::status;

// An answer with that body and Content-Type.
Response body_response(Status status, std::string body, std::string_view content_type);

// application/json; serialises the value compactly.
Response json_response(Status status, const nlohmann::json& body);

// application/json from already serialised JSON text.
Response json_text_response(Status status, std::string json_text);

// {"error": {...}} with the error's status.
Response error_response(const api::ApiError& error);

// 405 for a path that exists for other methods, with Allow listing them ("GET, HEAD").
Response method_not_allowed(const Request& request, const std::string& allowed);

// The Content-Type of a served file, by extension (application/octet-stream when unknown).
std::string_view mime_type(const std::filesystem::path& path);

}  // namespace nnm::http
