// Routing: patterns with "{}" and "{*}", 404 for unknown routes and unsafe paths, 405 with Allow, HEAD as GET without
// the body, errors as JSON.
#include <gtest/gtest.h>

#include <fstream>

#include "engine/common/errors.hpp"
#include "server/http/router.hpp"
#include "server/http/static_files.hpp"
#include "tests/server/support/server_process.hpp"

namespace nnm::http {
namespace {

using boost::beast::http::verb;

Request request(verb method, const std::string& target) { return Request(method, target, 11); }

nlohmann::json body(const Response& response) { return nlohmann::json::parse(response.body()); }

Router make_router() {
  Router router;
  router.add(verb::get, "/api/jobs/{}", [](const Request&, const PathParams& p) { return json_response(Status::ok, {{"job", p[0]}}); });
  router.add(verb::delete_, "/api/jobs/{}", [](const Request&, const PathParams&) { return json_response(Status::ok, {}); });
  router.add(verb::get, "/api/models/{}/meshes/{*}",
             [](const Request&, const PathParams& p) { return json_response(Status::ok, {{"model", p[0]}, {"mesh", p[1]}}); });
  router.add(verb::get, "/api/fail", [](const Request&, const PathParams&) -> Response { throw InputError("sigma_deg", "must be a number"); });
  router.add(verb::get, "/api/bug", [](const Request&, const PathParams&) -> Response { throw std::runtime_error("oops"); });
  router.set_fallback([](const Request& r, const PathParams& p) {
    return json_response(Status::ok, {{"static", p}, {"method", std::string(r.method_string())}});
  });
  return router;
}

TEST(Router, MatchesPatternsAndDecodesParameters) {
  const Router router = make_router();
  EXPECT_EQ(body(router.handle(request(verb::get, "/api/jobs/17")))["job"], "17");
  const nlohmann::json mesh = body(router.handle(request(verb::get, "/api/models/david%5Farm/meshes/sub/upper_arm.glb")));
  EXPECT_EQ(mesh["model"], "david_arm");
  EXPECT_EQ(mesh["mesh"], "sub/upper_arm.glb");
  EXPECT_EQ(body(router.handle(request(verb::get, "/index.html")))["static"], nlohmann::json::array({"index.html"}));
}

TEST(Router, AnswersErrorsAsJson) {
  const Router router = make_router();
  const Response missing = router.handle(request(verb::get, "/api/nothing"));
  EXPECT_EQ(missing.result(), Status::not_found);
  EXPECT_EQ(body(missing)["error"]["code"], "not_found");
  EXPECT_EQ(router.handle(request(verb::get, "/api/jobs/1/extra")).result(), Status::not_found);
  EXPECT_EQ(router.handle(request(verb::get, "/api/jobs/..")).result(), Status::not_found);
  EXPECT_EQ(router.handle(request(verb::get, "/api/models/x/meshes/..%2F..%2Fetc%2Fpasswd")).result(), Status::not_found);
  EXPECT_EQ(router.handle(request(verb::post, "/api/nothing")).result(), Status::not_found);  // no fallback under /api

  for (const verb method : {verb::put, verb::post, verb::options, verb::patch}) {
    const Response wrong_method = router.handle(request(method, "/api/jobs/3"));
    EXPECT_EQ(wrong_method.result(), Status::method_not_allowed);
    EXPECT_EQ(body(wrong_method)["error"]["code"], "method_not_allowed");
    EXPECT_EQ(std::string(wrong_method[boost::beast::http::field::allow]), "GET, HEAD, DELETE");
  }

  const Response input = router.handle(request(verb::get, "/api/fail"));
  EXPECT_EQ(input.result(), Status::bad_request);
  EXPECT_EQ(body(input)["error"]["code"], "wrong_type");
  EXPECT_EQ(body(input)["error"]["field"], "sigma_deg");
  const Response bug = router.handle(request(verb::get, "/api/bug"));
  EXPECT_EQ(bug.result(), Status::internal_server_error);
  EXPECT_TRUE(body(bug)["error"]["field"].is_null());
}

TEST(Router, AnswersHeadAsGetWithoutTheBody) {
  const Router router = make_router();
  const Response get = router.handle(request(verb::get, "/api/jobs/17"));
  const Response head = router.handle(request(verb::head, "/api/jobs/17"));
  EXPECT_EQ(head.result(), Status::ok);
  EXPECT_EQ(head.body(), "");
  EXPECT_EQ(std::string(head[boost::beast::http::field::content_length]), std::to_string(get.body().size()));
  // The fallback sees every method outside /api: it decides what it allows.
  EXPECT_EQ(router.handle(request(verb::head, "/index.html")).body(), "");
  EXPECT_EQ(body(router.handle(request(verb::post, "/index.html")))["method"], "POST");
}

// A store or conversion route runs on the blocking pool for HEAD as for GET: HEAD must not run it on an I/O thread.
TEST(Router, HeadGoesToTheBlockingPoolWhereGetDoes) {
  Router router;
  router.add(verb::get, "/api/results/{}", [](const Request&, const PathParams&) { return json_response(Status::ok, {}); },
             Work::blocking);
  router.add(verb::get, "/api/health", [](const Request&, const PathParams&) { return json_response(Status::ok, {}); });
  EXPECT_EQ(router.work(request(verb::get, "/api/results/3")), Work::blocking);
  EXPECT_EQ(router.work(request(verb::head, "/api/results/3")), Work::blocking);
  EXPECT_EQ(router.work(request(verb::head, "/api/health")), Work::quick);
}

TEST(StaticFiles, AllowGetAndHeadOnFilesAnd404Elsewhere) {
  const std::filesystem::path web = test::scratch_dir("router_static");
  std::ofstream(web / "index.html") << "<!doctype html>";
  Router router;
  router.set_fallback(static_files_handler(web));
  EXPECT_EQ(router.handle(request(verb::get, "/")).body(), "<!doctype html>");
  const Response head = router.handle(request(verb::head, "/index.html"));
  EXPECT_EQ(head.result(), Status::ok);
  EXPECT_EQ(head.body(), "");
  EXPECT_EQ(std::string(head[boost::beast::http::field::content_length]), "15");
  for (const verb method : {verb::put, verb::delete_, verb::options, verb::post, verb::patch}) {
    for (const std::string target : {"/index.html", "/"}) {
      const Response refused = router.handle(request(method, target));
      EXPECT_EQ(refused.result(), Status::method_not_allowed) << target;
      EXPECT_EQ(std::string(refused[boost::beast::http::field::allow]), "GET, HEAD");
      EXPECT_EQ(body(refused)["error"]["code"], "method_not_allowed");
    }
    EXPECT_EQ(router.handle(request(method, "/missing.html")).result(), Status::not_found);  // unknown paths stay 404
  }
  EXPECT_EQ(router.handle(request(verb::head, "/missing.html")).result(), Status::not_found);
}

}  // namespace
}  // namespace nnm::http
