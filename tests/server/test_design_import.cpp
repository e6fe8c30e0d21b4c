// `nnm import` (README "Mode design", on a cluster): a result of `nnm design --out` computed outside the server becomes
// a done design job of its store: `nnm serve` lists it, serves it unchanged and answers the same spec from it; a file
// that is not a design result for that model is refused naming --result.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <fstream>

#include "tests/server/support/api_helpers.hpp"
#include "tests/server/support/server_process.hpp"
#include "tests/server/support/shell_command.hpp"

namespace nnm::test {
namespace {

namespace fs = std::filesystem;

nlohmann::json import_spec() {
  return nlohmann::json::parse(R"({"sigma_deg": [5, 5, 5, [4, 6]], "q_eq_deg": [-26, 9, 7.5, 79],
      "target": {"energy": 0.02, "frequency_hz": 6, "generators": [3]}, "samples": 2, "refine": 0})");
}

TEST(DesignImport, AResultComputedElsewhereOpensAsADoneJob) {
  const fs::path dir = scratch_dir("design_import");
  const fs::path data = dir / "data";
  std::ofstream(dir / "spec.json") << import_spec().dump();
  const std::string nnm = NNM_BINARY;
  const std::string model = std::string(NNM_SOURCE_DIR) + "/meshes/david_arm/david_arm.json";
  ASSERT_EQ(run_shell(nnm + " design --model " + model + " --spec " + (dir / "spec.json").string() + " --out " +
                (dir / "result.json").string() + " 2> /dev/null").exit_code, 0);
  const std::string import = nnm + " import --data " + data.string() + " --model david_arm --spec " +
                             (dir / "spec.json").string() + " --result ";
  const auto [status, printed] = run_shell(import + (dir / "result.json").string() + " 2>&1");
  ASSERT_EQ(status, 0) << printed;
  const std::int64_t job = std::stoll(printed);

  // A result for other joints (another model's) is refused before the store is touched.
  nlohmann::json other = read_json(dir / "result.json");
  other["joints"] = {"a", "b", "c", "d"};
  std::ofstream(dir / "other.json") << other.dump();
  const auto [refused, message] = run_shell(import + (dir / "other.json").string() + " 2>&1");
  EXPECT_NE(refused, 0);
  EXPECT_NE(message.find("--result"), std::string::npos) << message;
  // A result that does not answer --spec, or whose candidates are not a design's, is refused naming the field, as
  // is a --data that is a file: each with one line and exit status 2 (an input error).
  const nlohmann::json result = read_json(dir / "result.json");
  ASSERT_FALSE(result["candidates"].empty()) << "the checks of a candidate need one";
  const auto refusal = [&](const std::string& command) {
    const auto [code, text] = run_shell(command + " 2>&1");
    EXPECT_EQ(code, 2) << text;
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
    return text;
  };
  const auto refused_result = [&](const std::string& pointer, const nlohmann::json& value) {
    nlohmann::json changed = result;
    changed[nlohmann::json::json_pointer(pointer)] = value;
    std::ofstream(dir / "changed.json") << changed.dump();
    return refusal(import + (dir / "changed.json").string());
  };
  nlohmann::json other_spec = import_spec();
  other_spec["samples"] = 3;
  std::ofstream(dir / "other_spec.json") << other_spec.dump();
  const std::string other_import = nnm + " import --data " + data.string() + " --model david_arm --spec " +
                                   (dir / "other_spec.json").string() + " --result " + (dir / "result.json").string();
  EXPECT_NE(refusal(other_import).find("spec"), std::string::npos);
  EXPECT_NE(refused_result("/spec/samples", 3).find("--result: spec"), std::string::npos);
  EXPECT_NE(refused_result("/candidates/0/score", nullptr).find("candidates[0].score"), std::string::npos);
  EXPECT_NE(refused_result("/candidates/0/q_eq_deg", {-26, 9, 7.5}).find("candidates[0].q_eq_deg"), std::string::npos);
  EXPECT_NE(refused_result("/found", "yes").find("found"), std::string::npos);
  std::ofstream(dir / "afile") << "not a store";
  const std::string to_file = nnm + " import --data " + (dir / "afile").string() + " --model david_arm --spec " +
                              (dir / "spec.json").string() + " --result " + (dir / "result.json").string();
  EXPECT_NE(refusal(to_file).find("--data"), std::string::npos);

  ServerProcess server(data, {"--workers", "1"});
  HttpClient http(server.port());
  const nlohmann::json status_json = http.get("/api/jobs/" + std::to_string(job)).json();
  EXPECT_EQ(status_json["state"], "done") << status_json.dump();
  EXPECT_EQ(status_json["kind"], "design");
  EXPECT_EQ(http.get("/api/results/" + std::to_string(job)).json(), read_json(dir / "result.json"));
  nlohmann::json body = import_spec();
  body["model"] = "david_arm";
  const HttpAnswer cached = http.post("/api/designs", body);
  EXPECT_EQ(cached.status, 200) << cached.body;
  EXPECT_EQ(cached.json()["job"], job);
}

}  // namespace
}  // namespace nnm::test
