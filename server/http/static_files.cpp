#include "server/http/static_files.hpp"

#include <fstream>
#include <iterator>

#include "server/http/safe_path.hpp"

namespace nnm::http {

std::optional<std::string> read_file_bytes(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return std::nullopt;
  std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (file.bad()) return std::nullopt;
  return bytes;
}

Handler static_files_handler(std::filesystem::path root) {
  return [root = std::move(root)](const Request& request, const PathParams& segments) {
    std::vector<std::string> parts = segments;
    if (!parts.empty() && parts.back().empty()) parts.pop_back();
    std::optional<std::filesystem::path> path = resolve_within(root, parts);
    if (path && std::filesystem::is_directory(*path)) {
      parts.push_back("index.html");
      path = resolve_within(root, parts);
    }
    if (!path || !std::filesystem::is_regular_file(*path)) return error_response({404, "not_found", "file not found", ""});
    // The router answers HEAD as GET without the body.
    const auto method = request.method();
    if (method != boost::beast::http::verb::get && method != boost::beast::http::verb::head)
      return method_not_allowed(request, "GET, HEAD");
    std::optional<std::string> bytes = read_file_bytes(*path);
    if (!bytes) return error_response({404, "not_found", "file not found", ""});
    Response response = body_response(Status::ok, std::move(*bytes), mime_type(*path));
    response.set(boost::beast::http::field::cache_control, "no-cache");
    return response;
  };
}

}  // namespace nnm::http
