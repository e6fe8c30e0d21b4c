// The REST API against `nnm serve` in a subprocess: every endpoint and every error of docs/api.md.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include <Eigen/Core>

#include "server/app/model_registry.hpp"
#include "tests/server/support/api_helpers.hpp"
#include "tests/server/support/server_process.hpp"
#include "tests/server/support/shell_command.hpp"

namespace nnm::test {
namespace {

using boost::beast::http::verb;

std::filesystem::path david_dir() { return std::filesystem::path(NNM_SOURCE_DIR) / "meshes" / "david_arm"; }

class Api : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    server_ = new ServerProcess(scratch_dir("api"), {"--max-duration", "600000", "--workers", "2"});
  }
  static void TearDownTestSuite() {
    delete server_;
    server_ = nullptr;
  }
  static unsigned short port() { return server_->port(); }
  static inline ServerProcess* server_ = nullptr;
};

// Asserts the standard error body and returns it.
nlohmann::json expect_error(const HttpAnswer& answer, int status, const std::string& code, const nlohmann::json& field) {
  EXPECT_EQ(answer.status, status) << answer.body;
  EXPECT_EQ(answer.header("content-type"), "application/json");
  const nlohmann::json body = nlohmann::json::parse(answer.body, nullptr, false);
  EXPECT_TRUE(body.contains("error")) << answer.body;
  if (!body.contains("error")) return body;
  EXPECT_EQ(body["error"]["code"], code) << answer.body;
  EXPECT_EQ(body["error"]["field"], field) << answer.body;
  EXPECT_TRUE(body["error"]["message"].is_string());
  return body;
}

TEST_F(Api, Health) {
  HttpClient http(port());
  const HttpAnswer answer = http.get("/api/health");
  ASSERT_EQ(answer.status, 200);
  const nlohmann::json health = answer.json();
  EXPECT_EQ(health["status"], "ok");
  EXPECT_EQ(health["version"], "0.1.0");
  EXPECT_EQ(health["workers"], 2);
  EXPECT_GE(health["models"].get<int>(), 2);
  EXPECT_TRUE(health["jobs"]["queued"].is_number_integer());
  // Keep-alive: a second request on the same connection.
  EXPECT_EQ(http.get("/api/health").status, 200);
}

// The served contract is the repository's docs/openapi.json byte for byte, and it names every route the server has.
TEST_F(Api, OpenApiDocumentIsTheRepositorysAndNamesEveryRoute) {
  HttpClient http(port());
  const HttpAnswer answer = http.get("/api/openapi.json");
  ASSERT_EQ(answer.status, 200);
  EXPECT_EQ(answer.header("content-type"), "application/json");
  std::ifstream file(std::filesystem::path(NNM_SOURCE_DIR) / "docs" / "openapi.json");
  const std::string repository_text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  EXPECT_EQ(answer.body, repository_text);
  const nlohmann::json paths = answer.json()["paths"];
  for (const char* route : {"/api/health", "/api/models", "/api/models/{id}", "/api/models/{id}/meshes/{path}",
                            "/api/modes", "/api/simulations", "/api/comparisons", "/api/jobs", "/api/jobs/{id}",
                            "/api/results/{id}", "/api/results/{id}.csv", "/api/openapi.json", "/api/linear_modes", "/api/designs"})
    EXPECT_TRUE(paths.contains(route)) << route;
}

TEST_F(Api, ModelsListsTheModelFilesById) {
  HttpClient http(port());
  const nlohmann::json models = http.get("/api/models").json()["models"];
  std::map<std::string, nlohmann::json> by_id;
  for (const nlohmann::json& m : models) by_id[m["id"]] = m;
  ASSERT_TRUE(by_id.count("david_arm"));
  ASSERT_TRUE(by_id.count("david_arm_hammer"));
  const nlohmann::json file = read_json(david_dir() / "david_arm.json");
  EXPECT_EQ(by_id["david_arm"]["name"], file["name"]);
  EXPECT_EQ(by_id["david_arm"]["dof"], file["joints"].size());
}

TEST_F(Api, ModelCarriesJointsPresetsTcpAndVisualsOfTheModelFile) {
  HttpClient http(port());
  const HttpAnswer answer = http.get("/api/models/david_arm");
  ASSERT_EQ(answer.status, 200);
  const nlohmann::json model = answer.json();
  const nlohmann::json file = read_json(david_dir() / "david_arm.json");
  ASSERT_EQ(model["joints"].size(), file["joints"].size());
  for (std::size_t i = 0; i < file["joints"].size(); ++i) {
    EXPECT_EQ(model["joints"][i]["name"], file["joints"][i]);
    EXPECT_EQ(model["joints"][i]["elastic_type"], file["elastic"]["default"]["type"]);
    // sigma range of the FSJ: 0 .. sigma_max_deg, converted rad -> deg and back (1e-12 deg of rounding).
    EXPECT_NEAR(model["joints"][i]["sigma_range_deg"][0].get<double>(), 0.0, 1e-12);
    EXPECT_NEAR(model["joints"][i]["sigma_range_deg"][1].get<double>(), file["elastic"]["default"]["sigma_max_deg"].get<double>(), 1e-12);
    EXPECT_LT(model["joints"][i]["lower"].get<double>(), model["joints"][i]["upper"].get<double>());
  }
  ASSERT_EQ(model["presets"].size(), file["presets"].size());
  for (std::size_t p = 0; p < file["presets"].size(); ++p) {
    EXPECT_EQ(model["presets"][p]["name"], file["presets"][p]["name"]);
    for (std::size_t i = 0; i < 4; ++i)
      EXPECT_NEAR(model["presets"][p]["q_eq_deg"][i].get<double>(), file["presets"][p]["q_eq_deg"][i].get<double>(), 1e-12);
  }
  EXPECT_EQ(model["tcp"]["name"], file["tcp"]["name"]);
  EXPECT_EQ(model["tcp"]["link"], file["tcp"]["link"]);
  ASSERT_EQ(model["bodies"].size(), 4u);
  for (std::size_t b = 0; b < 4; ++b) EXPECT_LT(model["bodies"][b]["parent"].get<int>(), static_cast<int>(b));
  const nlohmann::json& tcp_frame = model["frames"][model["tcp"]["frame"].get<int>()];
  EXPECT_EQ(tcp_frame["name"], file["tcp"]["name"]);
  int meshes = 0;
  for (const nlohmann::json& visual : model["visuals"]) {
    if (visual["shape"] != "mesh") continue;
    ++meshes;
    EXPECT_TRUE(visual["mesh_url"].is_string()) << visual.dump();
  }
  EXPECT_GE(meshes, 5);  // torso, shoulders, upper arm, forearm, hand
}

// The OBJ's vertex bounds, read independently of assimp.
std::pair<Eigen::Vector3d, Eigen::Vector3d> obj_bounds(const std::filesystem::path& obj) {
  std::ifstream file(obj);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = Eigen::Vector3d::Constant(-INFINITY);
  std::string line;
  while (std::getline(file, line)) {
    if (line.rfind("v ", 0) != 0) continue;
    std::istringstream in(line.substr(2));
    Eigen::Vector3d v;
    in >> v[0] >> v[1] >> v[2];
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  return {lo, hi};
}

std::uint32_t u32_at(const std::string& bytes, std::size_t offset) {
  std::uint32_t value;
  std::memcpy(&value, bytes.data() + offset, 4);
  return value;
}

TEST_F(Api, MeshesAreServedAsGlbWithTheObjGeometryAndCached) {
  HttpClient http(port());
  const nlohmann::json model = http.get("/api/models/david_arm").json();
  for (const nlohmann::json& visual : model["visuals"]) {
    if (visual["shape"] != "mesh") continue;
    const std::string url = visual["mesh_url"];
    const HttpAnswer glb = http.get(url);
    ASSERT_EQ(glb.status, 200) << url;
    EXPECT_EQ(glb.header("content-type"), "model/gltf-binary");
    ASSERT_GE(glb.body.size(), 20u);
    EXPECT_EQ(glb.body.substr(0, 4), "glTF");
    EXPECT_EQ(u32_at(glb.body, 4), 2u);                 // glTF 2.0
    EXPECT_EQ(u32_at(glb.body, 8), glb.body.size());    // total length
    EXPECT_EQ(glb.body.substr(16, 4), "JSON");          // first chunk
    const nlohmann::json gltf = nlohmann::json::parse(glb.body.substr(20, u32_at(glb.body, 12)));
    ASSERT_FALSE(gltf["meshes"].empty());
    // The positions' bounds are the OBJ's: float32 storage rounds coordinates of ~0.5 m by ~3e-8 m; 1e-6 m leaves room.
    const std::string stem = std::filesystem::path(url).stem().string();
    const auto [lo, hi] = obj_bounds(david_dir() / (stem + ".obj"));
    Eigen::Vector3d glb_lo = Eigen::Vector3d::Constant(INFINITY), glb_hi = Eigen::Vector3d::Constant(-INFINITY);
    for (const nlohmann::json& mesh : gltf["meshes"])
      for (const nlohmann::json& primitive : mesh["primitives"]) {
        const nlohmann::json& accessor = gltf["accessors"][primitive["attributes"]["POSITION"].get<int>()];
        for (int k = 0; k < 3; ++k) {
          glb_lo[k] = std::min(glb_lo[k], accessor["min"][k].get<double>());
          glb_hi[k] = std::max(glb_hi[k], accessor["max"][k].get<double>());
        }
      }
    EXPECT_LT((glb_lo - lo).cwiseAbs().maxCoeff(), 1e-6) << url;
    EXPECT_LT((glb_hi - hi).cwiseAbs().maxCoeff(), 1e-6) << url;
    const HttpAnswer again = http.get(url);
    EXPECT_EQ(again.header("x-nnm-cache"), "hit");
    EXPECT_EQ(again.body, glb.body);
  }
}

TEST_F(Api, StaticFilesOfTheDashboard) {
  HttpClient http(port());
  const std::filesystem::path web = std::filesystem::path(NNM_SOURCE_DIR) / "web";
  if (!std::filesystem::exists(web / "index.html")) GTEST_SKIP() << "no web/index.html in this checkout";
  const HttpAnswer index = http.get("/");
  ASSERT_EQ(index.status, 200);
  EXPECT_EQ(index.header("content-type"), "text/html; charset=utf-8");
  std::ifstream file(web / "index.html", std::ios::binary);
  EXPECT_EQ(index.body, std::string(std::istreambuf_iterator<char>(file), {}));
  EXPECT_EQ(http.get("/index.html").body, index.body);
  EXPECT_EQ(http.get("/no-such-file.js").status, 404);
}

TEST_F(Api, PathsThatLeaveTheirDirectoryAre404) {
  HttpClient http(port());
  // Model ids: "..", an absolute path, %-encoded separators and dots.
  for (const char* target : {"/api/models/..", "/api/models/../models", "/api/models/%2e%2e", "/api/models/%2Fetc%2Fpasswd",
                             "/api/models/..%2F..%2Fetc%2Fpasswd", "/api/models/david_arm%2F..%2Fdavid_arm"})
    expect_error(http.get(target), 404, "not_found", nullptr);
  // Mesh paths.
  for (const char* target : {"/api/models/david_arm/meshes/../david_arm.json", "/api/models/david_arm/meshes/..%2Fdavid_arm.glb",
                             "/api/models/david_arm/meshes/%2e%2e/%2e%2e/CMakeLists.glb",
                             "/api/models/david_arm/meshes/%2Fetc%2Fpasswd.glb", "/api/models/david_arm/meshes//etc/passwd.glb",
                             "/api/models/david_arm/meshes/david_arm.glb", "/api/models/david_arm/meshes/upper_arm.obj",
                             "/api/models/david_arm/meshes/upper_arm%00.glb"})
    expect_error(http.get(target), 404, "not_found", nullptr);
  // Static files.
  for (const char* target : {"/../CMakeLists.txt", "/%2e%2e/CMakeLists.txt", "/..%2fCMakeLists.txt", "//etc/passwd",
                             "/%2Fetc%2Fpasswd", "/src/..%2f..%2fCMakeLists.txt"})
    expect_error(http.get(target), 404, "not_found", nullptr);
}

TEST_F(Api, UnknownRoutesJobsAndResultsAre404AndWrongMethods405) {
  HttpClient http(port());
  expect_error(http.get("/api/nothing"), 404, "not_found", nullptr);
  expect_error(http.get("/api/jobs/999999"), 404, "not_found", nullptr);
  expect_error(http.get("/api/jobs/abc"), 404, "not_found", nullptr);
  expect_error(http.get("/api/jobs/-1"), 404, "not_found", nullptr);
  expect_error(http.del("/api/jobs/999999"), 404, "not_found", nullptr);
  expect_error(http.get("/api/results/999999"), 404, "not_found", nullptr);
  expect_error(http.get("/api/results/999999.csv"), 404, "not_found", nullptr);
  expect_error(http.get("/api/models/no_such_model"), 404, "not_found", nullptr);
  const HttpAnswer put = http.request(verb::put, "/api/jobs/1");
  expect_error(put, 405, "method_not_allowed", nullptr);
  EXPECT_EQ(put.header("allow"), "GET, HEAD, DELETE");
  expect_error(http.get("/api/simulations"), 405, "method_not_allowed", nullptr);
}

TEST_F(Api, BodiesOver1MiBAre413) {
  HttpClient http(port());
  const std::string body(1024 * 1024 + 1, ' ');
  const std::string request = "POST /api/simulations HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
                              "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
  expect_error(http.raw(request), 413, "too_large", nullptr);
  // Exactly 1 MiB is read (and then refused as JSON, not as size).
  const std::string limit(1024 * 1024, ' ');
  expect_error(http.raw("POST /api/simulations HTTP/1.1\r\nHost: x\r\nContent-Length: 1048576\r\n\r\n" + limit), 400,
               "malformed_json", nullptr);
}

TEST_F(Api, BadRequestBodiesName400And422Fields) {
  HttpClient http(port());
  auto post = [&](const std::string& body) { return http.request(verb::post, "/api/simulations", body); };
  expect_error(post("{\"model\": "), 400, "malformed_json", nullptr);
  expect_error(post("NaN"), 400, "malformed_json", nullptr);
  expect_error(post("[1, 2]"), 400, "wrong_type", nullptr);
  nlohmann::json body = quick_simulation();
  body.erase("model");
  expect_error(http.post("/api/simulations", body), 400, "missing_field", "model");
  body["model"] = 7;
  expect_error(http.post("/api/simulations", body), 400, "wrong_type", "model");
  body["model"] = "../david_arm";
  expect_error(http.post("/api/simulations", body), 422, "out_of_range", "model");
  body = quick_simulation();
  body["colour"] = "red";
  expect_error(http.post("/api/simulations", body), 400, "unknown_field", "colour");
  body = quick_simulation();
  body["duration"] = "long";
  expect_error(http.post("/api/simulations", body), 400, "wrong_type", "duration");
  // JSON has no NaN or Inf; a number that overflows to infinity is not JSON either.
  std::string infinite = quick_simulation().dump();
  infinite.replace(infinite.find("\"duration\":1.0"), std::string("\"duration\":1.0").size(), "\"duration\":1e999");
  expect_error(post(infinite), 400, "malformed_json", nullptr);
  // A key given twice leaves the meaning open: refused, not the last one taken.
  std::string twice = quick_simulation().dump();
  twice.insert(1, "\"duration\":1e9,");
  expect_error(post(twice), 400, "duplicate_key", "duration");
  // A NUL inside a name the user sent stays in the message (what() would have ended there).
  body = quick_simulation();
  body["preset"] = std::string("candidate 1\0x", 13);
  const nlohmann::json error = expect_error(http.post("/api/simulations", body), 422, "out_of_range", "preset");
  EXPECT_NE(error["error"]["message"].get<std::string>().find("(known: "), std::string::npos) << error.dump();
  body = quick_simulation();
  body["duration"] = -1.0;
  expect_error(http.post("/api/simulations", body), 422, "out_of_range", "duration");
  body["duration"] = 800000.0;  // above --max-duration 600000
  expect_error(http.post("/api/simulations", body), 422, "out_of_range", "duration");
  body = quick_simulation();
  body["preset"] = "candidate 9";
  expect_error(http.post("/api/simulations", body), 422, "out_of_range", "preset");
  // A long name comes back as its first 64 bytes and its length, cut between UTF-8 characters ("é" is 2 bytes).
  std::string long_name = "x";
  for (int i = 0; i < 3000; ++i) long_name += "\xC3\xA9";
  body["preset"] = long_name;
  const std::string long_message =
      expect_error(http.post("/api/simulations", body), 422, "out_of_range", "preset")["error"]["message"];
  EXPECT_NE(long_message.find("...' (6001 bytes)"), std::string::npos) << long_message;
  EXPECT_NE(long_message.find(long_name.substr(0, 63) + "...'"), std::string::npos) << long_message;
  EXPECT_LT(long_message.size(), 200u) << long_message;
  body = quick_simulation();
  body.erase("preset");
  body["sigma_deg"] = 12.0;  // FSJ range 0 .. 10 deg
  body["q_eq_deg"] = {-30, 10, -10, 100};
  expect_error(http.post("/api/simulations", body), 422, "out_of_range", "sigma_deg");
  body = quick_simulation();
  body["controller"] = {{"type", "teleport"}};
  expect_error(http.post("/api/simulations", body), 422, "out_of_range", "controller.type");
  body = quick_simulation();
  body["initial"] = {{"on_generator", 1}, {"energy", 60.0}};  // above --max-energy 50
  expect_error(http.post("/api/simulations", body), 422, "out_of_range", "initial.energy");
  // Issue f-sim 7: what needs no computation is refused before a job exists.
  body = quick_simulation();
  body["controller"] = {{"type", "energy_pumping"}};
  expect_error(http.post("/api/simulations", body), 400, "missing_field", "controller.target");
  body = quick_simulation();
  body["controller"] = {{"type", "free"}, {"motor_hold", "pd"}, {"target", {{"generator", 1}, {"energy", 0.5}}}};
  body["startup"] = {{"ramp_time", 3}, {"switch_time", 1}};
  expect_error(http.post("/api/simulations", body), 422, "out_of_range", "startup.switch_time");
  body = quick_simulation();
  body["impacts"] = nlohmann::json::object();
  expect_error(http.post("/api/simulations", body), 400, "missing_field", "impacts.z");
}

TEST_F(Api, SimulationJobResultCsvAndCacheHit) {
  HttpClient http(port());
  const nlohmann::json request = quick_simulation(0.5, 50.0);
  const HttpAnswer posted = http.post("/api/simulations", request);
  ASSERT_EQ(posted.status, 202) << posted.body;
  const std::int64_t job = posted.json()["job"];
  EXPECT_EQ(posted.header("location"), "/api/jobs/" + std::to_string(job));
  const nlohmann::json status = wait_for_job(http, job);
  ASSERT_EQ(status["state"], "done") << status.dump();
  EXPECT_EQ(status["kind"], "simulation");
  EXPECT_EQ(status["progress"], 1.0);
  EXPECT_TRUE(status["error"].is_null());
  EXPECT_EQ(status["result"], "/api/results/" + std::to_string(job));
  const HttpAnswer result = http.get("/api/results/" + std::to_string(job));
  ASSERT_EQ(result.status, 200);
  const nlohmann::json json = result.json();
  const std::size_t frames = json["frames"]["t"].size();
  EXPECT_EQ(frames, 26u);  // 0 .. 0.5 s at 50 Hz
  const HttpAnswer csv = http.get("/api/results/" + std::to_string(job) + ".csv");
  ASSERT_EQ(csv.status, 200);
  EXPECT_EQ(csv.header("content-type"), "text/csv; charset=utf-8");
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.body.begin(), csv.body.end(), '\n')), frames + 1);  // header + rows

  // The same request, spelled with the preset's values instead of its name: the stored result, not a new job.
  nlohmann::json spelled = request;
  spelled.erase("preset");
  spelled["sigma_deg"] = 5;
  spelled["q_eq_deg"] = {-30, 10, -10, 100};
  const HttpAnswer cached = http.post("/api/simulations", spelled);
  ASSERT_EQ(cached.status, 200) << cached.body;
  const nlohmann::json hit = cached.json();
  EXPECT_EQ(hit["job"], job);
  EXPECT_EQ(hit["state"], "done");
  EXPECT_EQ(hit["cached"], true);
  EXPECT_EQ(hit["result"], json);
  EXPECT_EQ(http.get("/api/results/" + std::to_string(job)).body, result.body);
}

TEST_F(Api, CancelAnswersAtOnceAndFreesTheWorker) {
  HttpClient http(port());
  const HttpAnswer posted = http.post("/api/simulations", long_simulation(90.0));
  ASSERT_EQ(posted.status, 202) << posted.body;
  const std::int64_t job = posted.json()["job"];
  ASSERT_EQ(wait_for_job(http, job, "running")["state"], "running");
  const auto before = std::chrono::steady_clock::now();
  const HttpAnswer cancelled = http.del("/api/jobs/" + std::to_string(job));
  ASSERT_EQ(cancelled.status, 200);
  EXPECT_EQ(cancelled.json()["state"], "cancelled");
  EXPECT_EQ(http.get("/api/jobs/" + std::to_string(job)).json()["state"], "cancelled");
  expect_error(http.get("/api/results/" + std::to_string(job)), 404, "not_found", nullptr);
  // The worker is free again while the 500000 s simulation would still run for minutes: the cancel reached the engine.
  bool freed = false;
  while (!freed && std::chrono::steady_clock::now() - before < std::chrono::seconds(60))
    freed = http.get("/api/health").json()["jobs"]["running"] == 0;
  EXPECT_TRUE(freed);
  // Cancelling a finished job leaves it as it is.
  EXPECT_EQ(http.del("/api/jobs/" + std::to_string(job)).json()["state"], "cancelled");
}

TEST_F(Api, ModesRequestErrorsNameTheirField) {
  HttpClient http(port());
  auto modes = [](std::initializer_list<std::pair<const std::string, nlohmann::json>> changes) {
    nlohmann::json body = small_modes();
    for (const auto& [key, value] : changes) body[key] = value;
    return body;
  };
  expect_error(http.post("/api/modes", modes({{"generators", {5}}})), 422, "out_of_range", "generators[0]");
  expect_error(http.post("/api/modes", modes({{"max_points", 300}})), 422, "out_of_range", "max_points");  // --max-points 200
  expect_error(http.post("/api/modes", modes({{"max_energy", 60.0}})), 422, "out_of_range", "max_energy");  // --max-energy 50
  expect_error(http.post("/api/modes", modes({{"max_energy", "high"}})), 400, "wrong_type", "max_energy");
  expect_error(http.post("/api/modes", modes({{"q_eq_deg", {-26, 9, 7.5, 79}}})), 422, "out_of_range", "preset");
  nlohmann::json explicit_equilibrium = {{"model", "david_arm"}, {"sigma_deg", 5}, {"q_eq_deg", {-26, 9, 7.5}}};
  expect_error(http.post("/api/modes", explicit_equilibrium), 422, "out_of_range", "q_eq_deg");
  explicit_equilibrium["q_eq_deg"] = {"a", 9, 7.5, 79};
  expect_error(http.post("/api/modes", explicit_equilibrium), 400, "wrong_type", "q_eq_deg[0]");
  explicit_equilibrium["q_eq_deg"] = {-26, 9, 7.5, 79};
  explicit_equilibrium["sigma_deg"] = -1;
  expect_error(http.post("/api/modes", explicit_equilibrium), 422, "out_of_range", "sigma_deg");
}

TEST_F(Api, ModesJobResultCsvAndCacheHit) {
  HttpClient http(port());
  const HttpAnswer posted = http.post("/api/modes", small_modes(4));
  ASSERT_EQ(posted.status, 202) << posted.body;
  const std::int64_t job = posted.json()["job"];
  const nlohmann::json status = wait_for_job(http, job);
  ASSERT_EQ(status["state"], "done") << status.dump();
  EXPECT_EQ(status["kind"], "modes");
  const HttpAnswer result = http.get("/api/results/" + std::to_string(job));
  const nlohmann::json json = result.json();
  ASSERT_EQ(json["generators"].size(), 4u);
  std::size_t points = 0;
  for (const nlohmann::json& generator : json["generators"]) points += generator["points"].size();
  EXPECT_EQ(points, 16u);  // 4 generators, 4 points each (the point budget)
  const std::string csv = http.get("/api/results/" + std::to_string(job) + ".csv").body;
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')), points + 1);
  const HttpAnswer cached = http.post("/api/modes", small_modes(4));
  ASSERT_EQ(cached.status, 200);
  EXPECT_EQ(cached.json()["job"], job);
  EXPECT_EQ(cached.json()["result"], json);

}

TEST_F(Api, ComparisonJobAndItsErrors) {
  HttpClient http(port());
  const nlohmann::json request = {{"model", "david_arm"}, {"preset", "candidate 2"}, {"generator", 1}, {"energy", 0.5},
                                  {"duration", 6.0}, {"sample_rate", 100.0}};  // the shortest: 1 s after the 5 s settle time
  nlohmann::json bad = request;
  bad["duration"] = 5.5;
  expect_error(http.post("/api/comparisons", bad), 422, "out_of_range", "duration");
  bad = request;
  bad["energy"] = 60.0;
  expect_error(http.post("/api/comparisons", bad), 422, "out_of_range", "energy");
  bad = request;
  bad["generator"] = 0;
  expect_error(http.post("/api/comparisons", bad), 422, "out_of_range", "generator");
  bad = request;
  bad["friction"] = "tripled";
  expect_error(http.post("/api/comparisons", bad), 422, "out_of_range", "friction");
  const HttpAnswer posted = http.post("/api/comparisons", request);
  ASSERT_EQ(posted.status, 202) << posted.body;
  const std::int64_t job = posted.json()["job"];
  const nlohmann::json status = wait_for_job(http, job);
  ASSERT_EQ(status["state"], "done") << status.dump();
  EXPECT_EQ(status["kind"], "comparison");
  const nlohmann::json result = http.get("/api/results/" + std::to_string(job)).json();
  ASSERT_EQ(result["rows"].size(), 4u);  // energy pumping, ESP tracking, non-modal, ESP with damping regulation
  const std::string csv = http.get("/api/results/" + std::to_string(job) + ".csv").body;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);  // header + 4 rows
}

// Issue 9, finding 5: every kind checks its request against the model before it becomes a job, and reads integers
// with a range check.
TEST_F(Api, EveryKindRefusesWhatTheModelCannotServeBeforeItBecomesAJob) {
  HttpClient http(port());
  // Outside shoulder_1's joint limit (upper 2.37 rad = 136 deg): the equilibrium check, for all three kinds.
  const nlohmann::json outside = {170, 9, 7.5, 79};
  nlohmann::json modes = {{"model", "david_arm"}, {"sigma_deg", 5}, {"q_eq_deg", outside}, {"max_points", 2}};
  expect_error(http.post("/api/modes", modes), 422, "out_of_range", "q_eq_deg");
  nlohmann::json simulation = quick_simulation();
  simulation.erase("preset");
  simulation["sigma_deg"] = 5;
  simulation["q_eq_deg"] = outside;
  expect_error(http.post("/api/simulations", simulation), 422, "out_of_range", "q_eq_deg");
  nlohmann::json comparison = {{"model", "david_arm"}, {"sigma_deg", 5}, {"q_eq_deg", outside}, {"generator", 1},
                               {"energy", 0.5}, {"duration", 1.0}};
  expect_error(http.post("/api/comparisons", comparison), 422, "out_of_range", "q_eq_deg");
  // A mode beyond the model's four.
  simulation = quick_simulation();
  simulation["initial"] = {{"on_generator", 5}, {"energy", 0.5}};
  expect_error(http.post("/api/simulations", simulation), 422, "out_of_range", "initial.on_generator");
  simulation = quick_simulation();
  simulation["controller"] = {{"type", "energy_pumping"}, {"target", {{"generator", 7}, {"energy", 0.5}}}};
  expect_error(http.post("/api/simulations", simulation), 422, "out_of_range", "controller.target.generator");
  comparison = {{"model", "david_arm"}, {"preset", "candidate 2"}, {"generator", 5}, {"energy", 0.5}, {"duration", 1.0}};
  expect_error(http.post("/api/comparisons", comparison), 422, "out_of_range", "generator");
}

TEST_F(Api, IntegersAreRangeCheckedAndWrongTypesAre400) {
  HttpClient http(port());
  nlohmann::json simulation = quick_simulation();
  simulation["initial"] = {{"on_generator", 1099511627776LL}, {"energy", 0.5}};  // 2^40: beyond int
  expect_error(http.post("/api/simulations", simulation), 400, "wrong_type", "initial.on_generator");
  simulation["initial"] = {{"on_generator", 1.5}, {"energy", 0.5}};
  expect_error(http.post("/api/simulations", simulation), 400, "wrong_type", "initial.on_generator");
  simulation["initial"] = {{"on_generator", 0}, {"energy", 0.5}};
  expect_error(http.post("/api/simulations", simulation), 422, "out_of_range", "initial.on_generator");
  for (const nlohmann::json& initial : {nlohmann::json("equilibrium"), nlohmann::json::array({1, 2}), nlohmann::json(3)}) {
    simulation["initial"] = initial;
    expect_error(http.post("/api/simulations", simulation), 400, "wrong_type", "initial");
  }
  nlohmann::json comparison = {{"model", "david_arm"}, {"preset", "candidate 2"}, {"generator", -1099511627776LL},
                               {"energy", 0.5}};
  expect_error(http.post("/api/comparisons", comparison), 400, "wrong_type", "generator");
  comparison["generator"] = 1.5;
  expect_error(http.post("/api/comparisons", comparison), 400, "wrong_type", "generator");
  nlohmann::json modes = small_modes();
  modes["max_points"] = 1e12;
  expect_error(http.post("/api/modes", modes), 400, "wrong_type", "max_points");
  modes = small_modes();
  modes["generators"] = {4294967297LL};  // 2^32 + 1: was cast to mode 1
  expect_error(http.post("/api/modes", modes), 400, "wrong_type", "generators[0]");
}

TEST_F(Api, MeaninglessScenarioNumbersAre422NamingTheField) {
  HttpClient http(port());
  const auto with = [](const char* key, const nlohmann::json& value) {
    nlohmann::json body = quick_simulation();
    body[key] = value;
    return body;
  };
  // The job that nothing could stop: a plate 1e300 m up.
  expect_error(http.post("/api/simulations", with("impacts", {{"z", 1e300}})), 422, "out_of_range", "impacts.z");
  expect_error(http.post("/api/simulations", with("impacts", {{"z", -0.5}, {"K", 1e300}})), 422, "out_of_range", "impacts.K");
  expect_error(http.post("/api/simulations", with("impacts", {{"z", -0.5}, {"d", 1e300}})), 422, "out_of_range", "impacts.d");
  expect_error(http.post("/api/simulations", with("sample_rate", 1e300)), 422, "out_of_range", "sample_rate");
  expect_error(http.post("/api/simulations", with("integrator", {{"rtol", 1e-300}})), 422, "out_of_range", "integrator.rtol");
  expect_error(http.post("/api/simulations", with("integrator", {{"max_step", 1e-300}})), 422, "out_of_range",
               "integrator.max_step");
  expect_error(http.post("/api/simulations", with("friction", {{"link", 1e300}})), 422, "out_of_range", "friction.link");
  EXPECT_EQ(http.post("/api/simulations", with("impacts", {{"z", -0.5}})).status, 202);
}

// A model whose URDF is not a tree (issue 9, finding 2): the server starts, says why on stderr, and offers the others.
TEST(ApiModels, AModelThatDoesNotLoadIsLeftOutAndReported) {
  const std::filesystem::path dir = scratch_dir("api_bad_model");
  const std::filesystem::path models = dir / "models";
  std::filesystem::create_directories(models / "good");
  std::filesystem::create_directories(models / "bad");
  for (const char* file : {"david_arm.urdf", "david_arm.json"}) std::filesystem::copy(david_dir() / file, models / "good" / file);
  std::filesystem::copy(david_dir() / "david_arm.json", models / "bad" / "cyclic_arm.json");
  std::ifstream source(david_dir() / "david_arm.urdf");
  std::stringstream urdf;
  urdf << source.rdbuf();
  std::string text = urdf.str();
  const std::string from = "<parent link=\"shoulder_2_link\"/>\n    <child link=\"upper_arm_link\"/>";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "<parent link=\"forearm_link\"/>\n    <child link=\"upper_arm_link\"/>");
  std::ofstream(models / "bad" / "david_arm.urdf") << text;

  std::vector<std::string> problems;
  const app::ModelRegistry registry = app::ModelRegistry::scan(models, problems);
  ASSERT_EQ(registry.entries().size(), 1u);
  EXPECT_EQ(registry.entries()[0]->id, "david_arm");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("cyclic_arm.json"), std::string::npos) << problems[0];
  EXPECT_NE(problems[0].find("joint 'upper_arm' is not reachable"), std::string::npos) << problems[0];

  ServerProcess server(dir / "data", {"--models", models.string()});
  HttpClient http(server.port());
  const nlohmann::json list = http.get("/api/models").json()["models"];
  ASSERT_EQ(list.size(), 1u) << list.dump();
  EXPECT_EQ(list[0]["id"], "david_arm");
}

TEST(ApiLimits, FullQueueIs429WithRetryAfterAndTheTimeLimitFailsAJob) {
  ServerProcess server(scratch_dir("api_limits"),
                       {"--workers", "1", "--queue", "1", "--max-duration", "2000000", "--job-timeout", "1.5"});
  HttpClient http(server.port());
  const std::int64_t first = http.post("/api/simulations", long_simulation(90.0)).json()["job"];
  ASSERT_EQ(wait_for_job(http, first, "running")["state"], "running");
  const HttpAnswer second = http.post("/api/simulations", long_simulation(90.0001));
  ASSERT_EQ(second.status, 202);
  const HttpAnswer third = http.post("/api/simulations", long_simulation(90.0002));
  expect_error(third, 429, "queue_full", nullptr);
  EXPECT_EQ(third.header("retry-after"), "5");
  // The same request as the running one is that job, not a new one, even with the queue full.
  const HttpAnswer same = http.post("/api/simulations", long_simulation(90.0));
  EXPECT_EQ(same.status, 202);
  EXPECT_EQ(same.json()["job"], first);
  const nlohmann::json failed = wait_for_job(http, first, "", std::chrono::seconds(30));
  EXPECT_EQ(failed["state"], "failed");
  EXPECT_EQ(failed["error"]["code"], "timeout");
}

// A models and a web directory whose files link out of them.
TEST(ApiSymlinks, LinksOutOfTheModelsAndWebDirectoriesAre404) {
  const std::filesystem::path dir = scratch_dir("api_symlinks");
  const std::filesystem::path models = dir / "models", web = dir / "web", outside = dir / "outside";
  std::filesystem::create_directories(models / "arm");
  std::filesystem::create_directories(web);
  std::filesystem::create_directories(outside);
  for (const char* file : {"david_arm.urdf", "david_arm.json"}) std::filesystem::copy(david_dir() / file, models / "arm" / file);
  // Every mesh the URDF names: the upper arm's links out, the others are real files.
  for (const auto& entry : std::filesystem::directory_iterator(david_dir())) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".obj" && ext != ".mtl") continue;
    if (entry.path().stem() == "upper_arm") {
      std::filesystem::copy(entry.path(), outside / entry.path().filename());
      std::filesystem::create_symlink(outside / entry.path().filename(), models / "arm" / entry.path().filename());
    } else {
      std::filesystem::copy(entry.path(), models / "arm" / entry.path().filename());
    }
  }
  // A model file outside, linked in: not offered.
  std::filesystem::copy(models / "arm" / "david_arm.json", outside / "outside_arm.json");
  std::filesystem::create_symlink(outside / "outside_arm.json", models / "arm" / "outside_arm.json");
  std::ofstream(web / "index.html") << "<!doctype html><title>t</title>";
  std::ofstream(outside / "secret.txt") << "secret";
  std::filesystem::create_symlink(outside / "secret.txt", web / "secret.txt");
  std::filesystem::create_directory_symlink(outside, web / "out");

  ServerProcess server(dir / "data", {"--models", models.string(), "--web", web.string()});
  HttpClient http(server.port());
  const nlohmann::json list = http.get("/api/models").json()["models"];
  ASSERT_EQ(list.size(), 1u) << list.dump();
  EXPECT_EQ(list[0]["id"], "david_arm");
  expect_error(http.get("/api/models/outside_arm"), 404, "not_found", nullptr);
  const nlohmann::json model = http.get("/api/models/david_arm").json();
  for (const nlohmann::json& visual : model["visuals"]) {
    if (visual["shape"] != "mesh") continue;
    if (visual["link"] == "upper_arm_link") {
      EXPECT_TRUE(visual["mesh_url"].is_null()) << visual.dump();
    } else {
      EXPECT_EQ(http.get(visual["mesh_url"].get<std::string>()).status, 200);
    }
  }
  expect_error(http.get("/api/models/david_arm/meshes/upper_arm.glb"), 404, "not_found", nullptr);
  EXPECT_EQ(http.get("/").status, 200);
  expect_error(http.get("/secret.txt"), 404, "not_found", nullptr);
  expect_error(http.get("/out/secret.txt"), 404, "not_found", nullptr);
}

// A model whose mesh file is not a mesh: the model's fault (422 naming the file, not where it lies), not a server bug.
TEST(ApiMeshes, AnUnreadableMeshIs422NamingItsFile) {
  const std::filesystem::path dir = scratch_dir("api_unreadable_mesh");
  const std::filesystem::path models = dir / "models" / "arm";
  std::filesystem::create_directories(models);
  for (const auto& entry : std::filesystem::directory_iterator(david_dir()))
    if (entry.is_regular_file()) std::filesystem::copy(entry.path(), models / entry.path().filename());
  std::ofstream(models / "upper_arm.obj", std::ios::trunc) << "";  // empty: nothing assimp can read
  ServerProcess server(dir / "data", {"--models", (dir / "models").string()});
  HttpClient http(server.port());
  const nlohmann::json body = expect_error(http.get("/api/models/david_arm/meshes/upper_arm.glb"), 422, "unreadable_mesh", nullptr);
  EXPECT_NE(body["error"]["message"].get<std::string>().find("upper_arm.obj"), std::string::npos) << body.dump();
  // without the server's directories (the scratch path is absolute)
  EXPECT_EQ(body["error"]["message"].get<std::string>().find(models.string()), std::string::npos) << body.dump();
  EXPECT_EQ(http.get("/api/models/david_arm/meshes/forearm.glb").status, 200);  // the others still convert
}

}  // namespace
}  // namespace nnm::test
