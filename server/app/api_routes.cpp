#include "server/app/api_routes.hpp"

#include <charconv>

#include "engine/common/errors.hpp"
#include "engine/common/given_text.hpp"
#include "engine/model/json_unique_keys.hpp"
#include "server/api/linear_modes_json.hpp"
#include "server/app/jobs_listing.hpp"
#include "server/app/openapi_document.hpp"
#include "server/assets/glb_export.hpp"

namespace nnm::app {
namespace {

using boost::beast::http::verb;
using http::PathParams;
using http::Request;
using http::Response;
using http::Status;

constexpr const char* kVersion = "0.1.0";

api::ApiException not_found(const std::string& what) { return api::ApiException({404, "not_found", what + " not found", ""}); }

// A job id from a path segment: decimal digits only, positive.
std::int64_t job_id(const std::string& text) {
  std::int64_t id = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), id);
  if (error != std::errc() || end != text.data() + text.size() || id < 1) throw not_found("job");
  return id;
}

Response health(const ApiContext& context) {
  const jobs::JobCounts counts = context.jobs->counts();
  const ws::HubStats ws = context.hub->stats();
  return http::json_response(Status::ok, {{"status", "ok"},
                                          {"version", kVersion},
                                          {"jobs", {{"queued", counts.queued}, {"running", counts.running}}},
                                          {"workers", counts.workers},
                                          {"models", context.models->entries().size()},
                                          {"ws", {{"sessions", ws.sessions},
                                                  {"subscriptions", ws.subscriptions},
                                                  {"slow_disconnects", ws.slow_disconnects}}}});
}

Response models(const ApiContext& context) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& entry : context.models->entries())
    list.push_back({{"id", entry->id}, {"name", entry->robot->name}, {"dof", entry->robot->dof()}});
  return http::json_response(Status::ok, {{"models", list}});
}

const ModelEntry& model(const ApiContext& context, const std::string& id) {
  const ModelEntry* entry = context.models->find(id);
  if (!entry) throw not_found("model " + quoted_given(id));
  return *entry;
}

// A message about a file with the file's directory left out: a client learns nothing of the server's file system.
std::string without_directory(std::string message, const std::filesystem::path& file) {
  const std::string directory = file.parent_path().string() + "/";
  for (std::size_t at = message.find(directory); at != std::string::npos; at = message.find(directory, at))
    message.erase(at, directory.size());
  return message;
}

Response mesh(const ApiContext& context, const PathParams& params) {
  const ModelEntry& entry = model(context, params[0]);
  const std::string& file = params[1];
  constexpr std::string_view kExtension = ".glb";
  if (file.size() <= kExtension.size() || file.compare(file.size() - kExtension.size(), kExtension.size(), kExtension) != 0)
    throw not_found("mesh");
  const auto found = entry.meshes.find(file.substr(0, file.size() - kExtension.size()));
  if (found == entry.meshes.end()) throw not_found("mesh");
  bool was_cached = false;
  std::shared_ptr<const std::string> glb;
  try {
    glb = context.meshes->glb(found->second, &was_cached);
  } catch (const assets::UnreadableMesh& e) {
    throw api::ApiException({422, "unreadable_mesh", without_directory(e.what(), found->second), ""});
  }
  Response response = http::body_response(Status::ok, *glb, "model/gltf-binary");
  response.set("X-Nnm-Cache", was_cached ? "hit" : "miss");
  response.set(boost::beast::http::field::cache_control, "max-age=3600");
  return response;
}

// The model a request body's "model" names.
const ModelEntry& body_model(const ApiContext& context, const nlohmann::json& body) {
  const auto model_field = body.find("model");
  if (model_field == body.end()) throw api::ApiException({400, "missing_field", "model: missing", "model"});
  if (!model_field->is_string()) throw api::ApiException({400, "wrong_type", "model: must be a string (a model id)", "model"});
  const ModelEntry* entry = context.models->find(model_field->get<std::string>());
  if (!entry)
    throw api::ApiException({422, "out_of_range", "model: no model '" + model_field->get<std::string>() + "' (see GET /api/models)", "model"});
  return *entry;
}

Response submit(const ApiContext& context, const JobKind& kind, const Request& request) {
  const nlohmann::json body = parse_json_body(request);
  jobs::JobSpec spec = kind.prepare(body, body_model(context, body), context.limits);
  const jobs::Submission submission = context.jobs->submit(std::move(spec));
  using Outcome = jobs::Submission::Outcome;
  switch (submission.outcome) {
    case Outcome::cached: {
      const std::string head = nlohmann::json({{"job", submission.job}, {"state", "done"}, {"cached", true}}).dump();
      // The stored result is spliced in as it is: exactly the CLI's JSON, never re-serialised.
      return http::json_text_response(Status::ok, head.substr(0, head.size() - 1) + ",\"result\":" + *submission.result + "}");
    }
    case Outcome::queued:
    case Outcome::existing: {
      Response response = http::json_response(
          Status::accepted, {{"job", submission.job}, {"state", jobs::to_string(submission.state)}, {"cached", false}});
      response.set(boost::beast::http::field::location, "/api/jobs/" + std::to_string(submission.job));
      return response;
    }
    case Outcome::queue_full: {
      Response response = http::error_response({429, "queue_full", "the job queue is full; retry later", ""});
      const auto seconds = context.jobs->config().retry_after.count();
      response.set(boost::beast::http::field::retry_after, std::to_string(seconds));
      return response;
    }
    case Outcome::stopping: break;
  }
  return http::error_response(api::shutting_down_error());
}

// Answered at once, not a job: milliseconds of engine work that must never wait behind the job queue.
Response linear_modes(const ApiContext& context, const Request& request) {
  const nlohmann::json body = parse_json_body(request);
  return http::json_response(Status::ok, api::linear_modes_answer(body, *body_model(context, body).robot));
}

Response job_status(const ApiContext& context, const std::string& id) {
  const std::optional<jobs::JobView> view = context.jobs->view(job_id(id));
  if (!view) throw not_found("job");
  return http::json_response(Status::ok, jobs::job_status_json(*view));
}

Response cancel(const ApiContext& context, const std::string& id) {
  const std::optional<jobs::JobView> view = context.jobs->cancel(job_id(id));
  if (!view) throw not_found("job");
  return http::json_response(Status::ok, jobs::job_status_json(*view));
}

Response result(const ApiContext& context, const std::string& name) {
  constexpr std::string_view kCsv = ".csv";
  const bool csv = name.size() > kCsv.size() && name.compare(name.size() - kCsv.size(), kCsv.size(), kCsv) == 0;
  const std::int64_t id = job_id(csv ? name.substr(0, name.size() - kCsv.size()) : name);
  const std::shared_ptr<const std::string> text = context.jobs->result(id);
  if (!text) throw not_found("result");
  if (!csv) return http::json_text_response(Status::ok, *text);
  const std::optional<jobs::JobView> view = context.jobs->view(id);
  for (const JobKind& kind : context.kinds)
    if (view && kind.name == view->kind)
      return http::body_response(Status::ok, kind.csv(nlohmann::json::parse(*text)), "text/csv; charset=utf-8");
  throw not_found("CSV of this result");
}

}  // namespace

nlohmann::json parse_json_body(const http::Request& request) {
  nlohmann::json body;
  try {
    body = parse_json_unique_keys(request.body());
  } catch (const nlohmann::json::exception&) {
    throw api::ApiException({400, "malformed_json", "the body is not JSON", ""});
  } catch (const InputError& e) {
    throw api::ApiException({400, "duplicate_key", e.message(), e.field()});
  }
  if (!body.is_object()) throw api::ApiException({400, "wrong_type", "the body must be a JSON object", ""});
  return body;
}

void add_api_routes(http::Router& router, std::shared_ptr<const ApiContext> context) {
  auto keep = [context](auto handler) {
    return [context, handler](const Request& request, const PathParams& params) { return handler(*context, request, params); };
  };
  // Work::blocking: the store (SQLite), mesh conversion (assimp), CSV rendering or linear modes; never on an I/O thread.
  using http::Work;
  router.add(verb::get, "/api/health", keep([](const ApiContext& x, const Request&, const PathParams&) { return health(x); }));
  router.add(verb::get, "/api/openapi.json", keep([](const ApiContext&, const Request&, const PathParams&) {
               return http::json_text_response(Status::ok, std::string(openapi_document()));
             }));
  router.add(verb::get, "/api/models", keep([](const ApiContext& x, const Request&, const PathParams&) { return models(x); }));
  router.add(verb::get, "/api/models/{}", keep([](const ApiContext& x, const Request&, const PathParams& p) {
               return http::json_response(Status::ok, model(x, p[0]).json);
             }));
  router.add(verb::get, "/api/models/{}/meshes/{*}",
             keep([](const ApiContext& x, const Request&, const PathParams& p) { return mesh(x, p); }), Work::blocking);
  for (std::size_t i = 0; i < context->kinds.size(); ++i)
    router.add(verb::post, context->kinds[i].path, keep([i](const ApiContext& x, const Request& request, const PathParams&) {
                 return submit(x, x.kinds[i], request);
               }), Work::blocking);
  router.add(verb::post, "/api/linear_modes", keep([](const ApiContext& x, const Request& request, const PathParams&) {
               return linear_modes(x, request);
             }), Work::blocking);
  add_jobs_listing_route(router, context);
  router.add(verb::get, "/api/jobs/{}", keep([](const ApiContext& x, const Request&, const PathParams& p) { return job_status(x, p[0]); }),
             Work::blocking);
  router.add(verb::delete_, "/api/jobs/{}", keep([](const ApiContext& x, const Request&, const PathParams& p) { return cancel(x, p[0]); }),
             Work::blocking);
  router.add(verb::get, "/api/results/{}", keep([](const ApiContext& x, const Request&, const PathParams& p) { return result(x, p[0]); }),
             Work::blocking);
}

}  // namespace nnm::app
