#pragma once
// The REST endpoints of docs/api.md on a Router.
#include <memory>
#include <vector>

#include "server/app/job_kind.hpp"
#include "server/app/model_registry.hpp"
#include "server/assets/mesh_cache.hpp"
#include "server/http/router.hpp"
#include "server/jobs/job_service.hpp"
#include "server/ws/hub.hpp"

namespace nnm::app {

// What the handlers use; everything must outlive the router.
struct ApiContext {
  const ModelRegistry* models = nullptr;
  assets::MeshCache* meshes = nullptr;
  jobs::JobService* jobs = nullptr;
  store::JobStore* store = nullptr;  // read-only listings (GET /api/jobs)
  ws::Hub* hub = nullptr;
  std::vector<JobKind> kinds;
  RequestLimits limits;
};

// A request's body as a JSON object; 400 malformed_json / duplicate_key / wrong_type otherwise.
nlohmann::json parse_json_body(const http::Request& request);

void add_api_routes(http::Router& router, std::shared_ptr<const ApiContext> context);

}  // namespace nnm::app
