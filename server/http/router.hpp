#pragma once
// Method + path-pattern routing of REST requests; handlers answer synchronously (engine work goes to server/jobs; store
// work to the blocking pool, see Work).
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "server/http/message.hpp"

namespace nnm::http {

// The decoded values of a pattern's "{}" segments (and of a trailing "{*}": the rest, joined by '/'), in order.
using PathParams = std::vector<std::string>;
using Handler = std::function<Response(const Request& request, const PathParams& params)>;

// Where a route's handler may run: on the connection's I/O thread (memory only), or, when it reads or writes the
// store or converts, on a thread of the blocking pool (HttpService::offload).
enum class Work { quick, blocking };

class Router {
 public:
  // Pattern: "/api/jobs/{}" ("{}" = one segment), "/api/models/{}/meshes/{*}" ("{*}" = one or more trailing segments).
  // body_limit_bytes: the route's own request-body limit, in place of HttpLimits::body_limit_bytes.
  void add(boost::beast::http::verb method, const std::string& pattern, Handler handler, Work work = Work::quick,
           std::optional<std::uint64_t> body_limit_bytes = std::nullopt);
  // The Work of the route the request goes to (quick for an unrouted request: its answer is an error or a file).
  Work work(const Request& request) const;
  // The own body limit of the route the request (its header is enough) goes to; nullopt for the connection's default.
  std::optional<std::uint64_t> body_limit(const Request& request) const;
  // Answers requests outside /api that no route matched, whatever their method (static files); without one they are 404.
  void set_fallback(Handler handler) { fallback_ = std::move(handler); }
  // The answer: the handler's, or 404 / 405 / the ApiException's error / 422 for an InputError / 500 for other exceptions.
  // HEAD is answered as GET without the body (Content-Length stays the GET's); a GET route allows HEAD too.
  Response handle(const Request& request) const;

 private:
  struct Route {
    boost::beast::http::verb method;
    std::vector<std::string> pattern;
    Handler handler;
    Work work;
    std::optional<std::uint64_t> body_limit_bytes;
  };
  // The route of that method the request's path matches, or null.
  const Route* route_of(const Request& request) const;
  Response answer(const Request& request) const;
  static bool match(const std::vector<std::string>& pattern, const std::vector<std::string>& segments, PathParams& params);
  std::vector<Route> routes_;
  Handler fallback_;
};

}  // namespace nnm::http
