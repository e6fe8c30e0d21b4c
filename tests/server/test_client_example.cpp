// docs/client_example.py, the dependency-free Python client of docs/api.md, run against `nnm serve`: it must follow a
// modes job to its end and print what the stored result says.
#include <gtest/gtest.h>

#include <string>

#include "tests/server/support/api_helpers.hpp"
#include "tests/server/support/server_process.hpp"
#include "tests/server/support/shell_command.hpp"

namespace nnm::test {
namespace {

TEST(ClientExample, FollowsAModesJobOverTheWebSocketAndFetchesItsResult) {
  if (run_shell("python3 --version 2>&1").exit_code != 0)
    GTEST_SKIP() << "python3 is not installed (deps/apt.txt lists it)";
  ServerProcess server(scratch_dir("client_example"));
  const std::string url = "http://127.0.0.1:" + std::to_string(server.port());
  const CommandOutput out = run_shell("python3 " NNM_SOURCE_DIR "/docs/client_example.py --url " + url +
                                      " --generators 1 --max-points 6 2>&1");
  ASSERT_EQ(out.exit_code, 0) << out.text;
  HttpClient http(server.port());
  const nlohmann::json jobs = http.get("/api/jobs").json()["jobs"];
  ASSERT_EQ(jobs.size(), 1u);
  const nlohmann::json result = http.get(jobs[0]["result"].get<std::string>()).json();
  const nlohmann::json& points = result["generators"][0]["points"];
  ASSERT_EQ(points.size(), 6u);
  // Every streamed point was printed, then the summary of the stored result's last point.
  int printed_points = 0;
  for (std::size_t at = out.text.find("  generator 1: E = "); at != std::string::npos;
       at = out.text.find("  generator 1: E = ", at + 1))
    ++printed_points;
  EXPECT_EQ(printed_points, 6) << out.text;
  EXPECT_NE(out.text.find("job " + std::to_string(jobs[0]["job"].get<int>()) + ": done"), std::string::npos) << out.text;
  EXPECT_NE(out.text.find("generator 1: 6 points, stopped by point_budget"), std::string::npos) << out.text;
}

}  // namespace
}  // namespace nnm::test
