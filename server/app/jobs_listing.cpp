#include "server/app/jobs_listing.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <optional>
#include <string_view>
#include <utility>

#include "engine/common/angles.hpp"
#include "server/http/safe_path.hpp"
#include "server/jobs/job_messages.hpp"
#include "server/jobs/job_state.hpp"

namespace nnm::app {
namespace {

using http::Request;
using http::Response;
using nlohmann::json;

constexpr int kDefaultLimit = 20;
constexpr int kMaxLimit = 100;  // bounds the store query of one request (on the blocking pool)
constexpr std::int64_t kMaxOffset = std::numeric_limits<std::int64_t>::max() / 2;  // offset + limit cannot overflow

struct Page {
  std::int64_t offset = 0;
  int limit = kDefaultLimit;
  std::int64_t job = 0;  // > 0: that one job (a page of 0 or 1), for a dashboard URL that reopens a result
};

api::ApiException bad_parameter(int status, const std::string& code, const std::string& name, const std::string& why) {
  return api::ApiException({status, code, name + ": " + why, name});
}

// A decimal integer in min .. max.
std::int64_t parameter_value(std::string_view name, std::string_view text, std::int64_t min, std::int64_t max) {
  std::int64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error == std::errc::result_out_of_range || (error == std::errc() && end == text.data() + text.size() && (value < min || value > max)))
    throw bad_parameter(422, "out_of_range", std::string(name), "must be " + std::to_string(min) + " .. " + std::to_string(max));
  if (error != std::errc() || end != text.data() + text.size() || text.empty())
    throw bad_parameter(400, "wrong_type", std::string(name), "must be a whole number");
  return value;
}

// One query parameter (decoded) into the page.
void page_parameter(Page& page, std::string_view key, std::string_view value) {
  if (key == "offset") page.offset = parameter_value(key, value, 0, kMaxOffset);
  else if (key == "limit") page.limit = static_cast<int>(parameter_value(key, value, 1, kMaxLimit));
  else if (key == "job") page.job = parameter_value(key, value, 1, std::numeric_limits<std::int64_t>::max());
  else throw bad_parameter(400, "unknown_field", std::string(key), "unknown parameter (offset, limit, job)");
}

// offset and limit from the query string; any other key is an error, as in request bodies.
Page page_of(std::string_view target) {
  Page page;
  const std::size_t question = target.find('?');
  std::string_view query = question == std::string_view::npos ? std::string_view() : target.substr(question + 1);
  while (!query.empty()) {
    const std::size_t amp = query.find('&');
    const std::string_view pair = query.substr(0, amp);
    query = amp == std::string_view::npos ? std::string_view() : query.substr(amp + 1);
    if (pair.empty()) continue;
    const std::size_t eq = pair.find('=');
    const std::optional<std::string> key = http::percent_decode(pair.substr(0, eq));
    const std::optional<std::string> value =
        http::percent_decode(eq == std::string_view::npos ? std::string_view() : pair.substr(eq + 1));
    if (!key || !value)
      throw bad_parameter(400, "wrong_type", std::string(pair.substr(0, eq)), "holds a malformed %-escape");
    page_parameter(page, *key, *value);
  }
  return page;
}

// "5/5/5/5 deg": radians of a canonical request in degrees, to 0.1 deg.
std::string degrees(const json& radians) {
  std::string out;
  for (const json& v : radians) {
    char text[32];
    std::snprintf(text, sizeof text, "%s%g", out.empty() ? "" : "/", std::round(v.get<double>() * kDegPerRad * 10.0) / 10.0);
    out += text;
  }
  return out + " deg";
}

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

// "(0/0/-0.5)" from a 3-vector.
std::string triple(const json& v) {
  return "(" + number(v.at(0)) + "/" + number(v.at(1)) + "/" + number(v.at(2)) + ")";
}

// The canonical plate is a point and a normal (a horizontal one given by "z" is stored so too).
std::string plate_summary(const json& impacts) {
  return "plate through " + triple(impacts.at("point")) + " m, normal " + triple(impacts.at("normal"));
}

// One line a researcher recognises a job by: stiffness, equilibrium, and what the kind varies.
std::string design_summary(const json& request) {
  const json& target = request.at("target");
  std::string out = "design, " + request.at("samples").dump() + " samples, target " + number(target.at("energy_J")) + " J";
  if (target.at("frequency_hz").is_number()) out += ", " + number(target["frequency_hz"]) + " Hz";
  return out;
}

std::string setup_summary(const std::string& kind, const json& request) {
  if (kind == "design") return design_summary(request);  // its sigma and equilibrium are ranges, not one setup
  std::string out = "sigma " + degrees(request.at("sigma_rad"));
  // every request but a design holds the equilibrium as given: q_eq or theta, the other null
  for (const auto& [key, name] : {std::pair{"q_eq_rad", ", q_eq "}, std::pair{"theta_rad", ", theta "}}) {
    if (!request.contains(key) || !request[key].is_array()) continue;
    out += name + degrees(request[key]);
    break;
  }
  if (kind == "modes")
    return out + ", generators " + request.at("generators").dump() + ", up to " + number(request.at("max_energy_J")) + " J";
  if (kind == "comparison")
    return out + ", G" + request.at("generator").dump() + " at " + number(request.at("energy")) + " J, " +
           request.at("friction").get<std::string>() + " friction, " + number(request.at("duration")) + " s";
  if (kind != "simulation") return out + " (" + kind + ")";
  const json& controller = request.at("controller");
  const json target = controller.value("target", json());
  out += ", " + controller.at("type").get<std::string>();
  if (target.is_object()) out += " G" + target.at("generator").dump() + " at " + number(target.at("energy")) + " J";
  if (request.at("impacts").is_object()) out += ", " + plate_summary(request["impacts"]);
  return out + ", " + number(request.at("duration")) + " s";
}

json listing_entry(const store::JobRecord& record) {
  // the stored request is the cache key: {"model_fingerprint", "request": the canonical request}
  const json key = json::parse(record.request_json, nullptr, false);
  const json request = key.is_object() ? key.value("request", json()) : json();
  std::string summary;
  try {
    summary = setup_summary(record.kind, request);
  } catch (const json::exception&) {
    summary = "(setup not readable)";  // a request stored by an older version: the listing still shows the job
  }
  return {{"job", record.id},
          {"kind", record.kind},
          {"model", request.is_object() ? request.value("model", "") : ""},
          {"setup", summary},
          {"state", record.state},
          {"created_unix_s", record.created_unix_s},
          {"finished_unix_s", record.finished_unix_s > 0.0 ? json(record.finished_unix_s) : json(nullptr)},
          {"result", record.has_result ? json(jobs::result_url(record.id)) : json(nullptr)}};
}

Response list_jobs(const ApiContext& context, const Request& request) {
  const boost::beast::string_view target = request.target();
  const Page page = page_of(std::string_view(target.data(), target.size()));
  // one row more than asked tells whether a next page exists
  std::vector<store::JobRecord> records;
  if (page.job > 0) {
    if (std::optional<store::JobRecord> record = context.store->job(page.job)) records.push_back(std::move(*record));
  } else {
    records = context.store->recent_jobs(page.offset, page.limit + 1);
  }
  const bool more = page.job == 0 && static_cast<int>(records.size()) > page.limit;
  if (more) records.pop_back();
  json jobs = json::array();
  for (const store::JobRecord& record : records) jobs.push_back(listing_entry(record));
  return http::json_response(http::Status::ok, {{"jobs", jobs},
                                                {"offset", page.offset},
                                                {"limit", page.limit},
                                                {"next_offset", more ? json(page.offset + page.limit) : json(nullptr)}});
}

}  // namespace

void add_jobs_listing_route(http::Router& router, std::shared_ptr<const ApiContext> context) {
  router.add(boost::beast::http::verb::get, "/api/jobs",
             [context](const Request& request, const http::PathParams&) { return list_jobs(*context, request); },
             http::Work::blocking);  // a store query: never on an I/O thread
}

}  // namespace nnm::app
