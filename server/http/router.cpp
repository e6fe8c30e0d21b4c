#include "server/http/router.hpp"

#include <exception>

#include "engine/common/errors.hpp"
#include "server/http/safe_path.hpp"

namespace nnm::http {
namespace {

std::vector<std::string> split_pattern(const std::string& pattern) {
  std::vector<std::string> parts;
  std::size_t start = 1;
  while (start <= pattern.size()) {
    const std::size_t slash = pattern.find('/', start);
    parts.push_back(pattern.substr(start, slash == std::string::npos ? std::string::npos : slash - start));
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  return parts;
}

api::ApiError not_found(const std::string& what) { return {404, "not_found", what + " not found", ""}; }

// HEAD goes where GET goes (and is answered without the body).
boost::beast::http::verb routed_method(const Request& request) {
  using boost::beast::http::verb;
  return request.method() == verb::head ? verb::get : request.method();
}

}  // namespace

void Router::add(boost::beast::http::verb method, const std::string& pattern, Handler handler, Work work,
                 std::optional<std::uint64_t> body_limit_bytes) {
  routes_.push_back({method, split_pattern(pattern), std::move(handler), work, body_limit_bytes});
}

const Router::Route* Router::route_of(const Request& request) const {
  const auto segments = decode_path_segments(std::string(request.target()));
  if (!segments) return nullptr;
  PathParams params;
  for (const Route& route : routes_)
    if (route.method == routed_method(request) && match(route.pattern, *segments, params)) return &route;
  return nullptr;
}

Work Router::work(const Request& request) const {
  const Route* route = route_of(request);
  return route ? route->work : Work::quick;
}

std::optional<std::uint64_t> Router::body_limit(const Request& request) const {
  const Route* route = route_of(request);
  return route ? route->body_limit_bytes : std::nullopt;
}

bool Router::match(const std::vector<std::string>& pattern, const std::vector<std::string>& segments, PathParams& params) {
  params.clear();
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] == "{*}") {
      if (i >= segments.size()) return false;
      std::string rest;
      for (std::size_t j = i; j < segments.size(); ++j) {
        if (segments[j].empty()) return false;
        rest += (j > i ? "/" : "") + segments[j];
      }
      params.push_back(rest);
      return true;
    }
    if (i >= segments.size()) return false;
    if (pattern[i] == "{}") {
      if (segments[i].empty()) return false;
      params.push_back(segments[i]);
    } else if (pattern[i] != segments[i]) {
      return false;
    }
  }
  return pattern.size() == segments.size();
}

Response Router::handle(const Request& request) const {
  Response response = answer(request);
  if (request.method() == boost::beast::http::verb::head) response.body().clear();
  return response;
}

Response Router::answer(const Request& request) const {
  using boost::beast::http::verb;
  const std::string target(request.target());
  const auto segments = decode_path_segments(target);
  if (!segments) return error_response(not_found("path"));
  const verb method = routed_method(request);
  try {
    PathParams params;
    std::string allowed;
    for (const Route& route : routes_) {
      if (!match(route.pattern, *segments, params)) continue;
      if (route.method == method) return route.handler(request, params);
      allowed += (allowed.empty() ? "" : ", ") + std::string(boost::beast::http::to_string(route.method));
      if (route.method == verb::get) allowed += ", HEAD";
    }
    if (!allowed.empty()) return method_not_allowed(request, allowed);
    const bool is_api = !segments->empty() && (*segments)[0] == "api";
    if (!is_api && fallback_) return fallback_(request, *segments);
    return error_response(not_found("route"));
  } catch (const api::ApiException& e) {
    return error_response(e.error());
  } catch (const InputError& e) {
    return error_response(api::api_error_from_input(e));
  } catch (const std::exception& e) {
    return error_response({500, "internal", e.what(), ""});
  }
}

}  // namespace nnm::http
