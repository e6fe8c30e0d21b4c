#include "server/http/message.hpp"

#include <utility>

namespace nnm::http {

Response body_response(Status status, std::string body, std::string_view content_type) {
  Response response(status, 11);
  response.set(boost::beast::http::field::server, "nnmlab");
  response.set(boost::beast::http::field::content_type, boost::beast::string_view(content_type.data(), content_type.size()));
  response.body() = std::move(body);
  response.prepare_payload();
  return response;
}

Response json_response(Status status, const nlohmann::json& body) {
  return json_text_response(status, body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}

Response json_text_response(Status status, std::string json_text) {
  return body_response(status, std::move(json_text), "application/json");
}

Response error_response(const api::ApiError& error) {
  return json_response(static_cast<Status>(error.status), api::error_body(error));
}

Response method_not_allowed(const Request& request, const std::string& allowed) {
  Response response = error_response({405, "method_not_allowed", std::string(request.method_string()) + " not allowed here", ""});
  response.set(boost::beast::http::field::allow, allowed);
  return response;
}

std::string_view mime_type(const std::filesystem::path& path) {
  const std::string ext = path.extension().string();
  if (ext == ".html" || ext == ".htm") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json" || ext == ".map") return "application/json";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".png") return "image/png";
  if (ext == ".jpg" || ext == ".jpeg") return "image/jpeg";
  if (ext == ".ico") return "image/x-icon";
  if (ext == ".wasm") return "application/wasm";
  if (ext == ".glb") return "model/gltf-binary";
  if (ext == ".csv") return "text/csv; charset=utf-8";
  if (ext == ".txt") return "text/plain; charset=utf-8";
  if (ext == ".woff2") return "font/woff2";
  return "application/octet-stream";
}

}  // namespace nnm::http
