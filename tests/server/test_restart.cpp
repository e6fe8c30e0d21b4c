// Persistence across processes: kill -9 mid-job keeps every finished result and leaves the killed job interrupted (it
// runs again when asked again); SIGTERM lets a short job finish, interrupts a long one, keeping what it computed as its
// result, and exits 0; a stored result damaged between runs is never served.
#include <gtest/gtest.h>

#include <csignal>

#include "tests/server/support/api_helpers.hpp"
#include "tests/server/support/file_bytes.hpp"
#include "tests/server/support/server_process.hpp"

namespace nnm::test {
namespace {

const std::vector<std::string> kArgs = {"--max-duration", "600000"};

TEST(Restart, KillNineKeepsResultsAndTheKilledJobReadsInterrupted) {
  const std::filesystem::path data = scratch_dir("restart_kill");
  FinishedSimulation done;
  std::int64_t killed_job = 0;
  {
    ServerProcess server(data, kArgs);
    HttpClient http(server.port());
    done = run_simulation(http, quick_simulation(0.5, 50.0));
    ASSERT_EQ(done.state, "done");
    killed_job = http.post("/api/simulations", long_simulation(94.0)).json()["job"];
    ASSERT_EQ(wait_for_job(http, killed_job, "running")["state"], "running");
    EXPECT_EQ(server.stop(SIGKILL), 128 + SIGKILL);
  }
  ServerProcess server(data, kArgs);
  HttpClient http(server.port());
  EXPECT_EQ(http.get("/api/results/" + std::to_string(done.job)).body, done.result_body);
  const nlohmann::json killed = http.get("/api/jobs/" + std::to_string(killed_job)).json();
  EXPECT_EQ(killed["state"], "interrupted");
  EXPECT_EQ(killed["kind"], "simulation");
  EXPECT_EQ(http.get("/api/results/" + std::to_string(killed_job)).status, 404);
  // The finished request is a cache hit in the new process.
  const HttpAnswer cached = http.post("/api/simulations", quick_simulation(0.5, 50.0));
  ASSERT_EQ(cached.status, 200);
  EXPECT_EQ(cached.json()["job"], done.job);
  // The interrupted one runs again, as a new job.
  const HttpAnswer again = http.post("/api/simulations", long_simulation(94.0));
  ASSERT_EQ(again.status, 202);
  const std::int64_t rerun = again.json()["job"];
  EXPECT_GT(rerun, killed_job);
  EXPECT_EQ(wait_for_job(http, rerun, "running")["state"], "running");
  EXPECT_EQ(http.del("/api/jobs/" + std::to_string(rerun)).json()["state"], "cancelled");
}

TEST(Restart, SigtermFinishesShortJobsInterruptsLongOnesAndExitsZero) {
  const std::filesystem::path data = scratch_dir("restart_term");
  std::int64_t short_job = 0, long_job = 0;
  {
    std::vector<std::string> args = kArgs;
    args.insert(args.end(), {"--shutdown-grace", "10", "--workers", "2"});
    ServerProcess server(data, args);
    HttpClient http(server.port());
    long_job = http.post("/api/simulations", long_simulation(96.0)).json()["job"];
    ASSERT_EQ(wait_for_job(http, long_job, "running")["state"], "running");
    // A quarter of a second of computing (a few seconds with sanitizers): finishes within the grace time.
    short_job = http.post("/api/simulations", moving_simulation(20.0, 10.0)).json()["job"];
    while (http.get("/api/jobs/" + std::to_string(short_job)).json()["state"] == "queued")
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    const auto before = std::chrono::steady_clock::now();
    EXPECT_EQ(server.stop(SIGTERM, std::chrono::seconds(40)), 0);
    // It let the short job finish, then stopped the long one at the end of the 10 s grace.
    EXPECT_GT(std::chrono::steady_clock::now() - before, std::chrono::seconds(9));
    EXPECT_NE(server.output().find("nnm serve: stopped"), std::string::npos) << server.output();
  }
  ServerProcess server(data, kArgs);
  HttpClient http(server.port());
  EXPECT_EQ(http.get("/api/jobs/" + std::to_string(short_job)).json()["state"], "done");
  const nlohmann::json interrupted = http.get("/api/jobs/" + std::to_string(long_job)).json();
  EXPECT_EQ(interrupted["state"], "interrupted");
  // What it computed in the grace time is its result (stopped as a cancel stops it), never a cached one.
  ASSERT_TRUE(interrupted["result"].is_string()) << interrupted.dump();
  const nlohmann::json partial = http.get(interrupted["result"].get<std::string>()).json();
  EXPECT_EQ(partial["stop"]["reason"], "cancelled") << partial["stop"].dump();
  // simulated until the grace ended (0 s when a loaded machine was still computing the target mode)
  EXPECT_GE(partial["stop"]["end_time"].get<double>(), 0.0);
  EXPECT_LT(partial["stop"]["end_time"].get<double>(), 96.0);
  EXPECT_GE(partial["frames"]["t"].size(), 1u);  // frames every 20 s: t = 0 at least
  const nlohmann::json listed = http.get("/api/jobs?job=" + std::to_string(long_job)).json()["jobs"][0];
  EXPECT_EQ(listed["result"], interrupted["result"]);
  const nlohmann::json again = http.post("/api/simulations", long_simulation(96.0)).json();
  EXPECT_EQ(again["cached"], false) << again.dump();  // the request runs again
  EXPECT_NE(again["job"], long_job);
  http.del("/api/jobs/" + std::to_string(again["job"].get<std::int64_t>()));
}

// Flips 50 bytes of the text in the file, in 150 bytes of it that lie there in one piece (all payload, no page pointer).
void flip_bytes_of(const std::filesystem::path& file, const std::string& text) {
  std::string bytes = read_bytes(file);
  std::size_t at = std::string::npos;
  for (std::size_t k = 0; at == std::string::npos && k + 150 <= text.size(); k += 150) at = bytes.find(text.substr(k, 150));
  ASSERT_NE(at, std::string::npos);
  for (std::size_t i = 0; i < 50; ++i) bytes[at + 3 * i] = static_cast<char>(bytes[at + 3 * i] ^ 0xa5);
  write_bytes(file, bytes);
}

TEST(Restart, AStoredResultWithFlippedBytesIsNeverServedAndItsRequestRunsAgain) {
  const std::filesystem::path data = scratch_dir("restart_flipped");
  FinishedSimulation stored;
  {
    ServerProcess server(data, kArgs);
    HttpClient http(server.port());
    stored = run_simulation(http, quick_simulation(0.5, 50.0));
    ASSERT_EQ(stored.state, "done");
    ASSERT_EQ(server.stop(SIGTERM), 0);  // closes the store: everything is in the main file
  }
  flip_bytes_of(data / "nnmlab.sqlite", stored.result_body);
  ServerProcess server(data, kArgs);
  HttpClient http(server.port());
  const HttpAnswer result = http.get("/api/results/" + std::to_string(stored.job));
  EXPECT_EQ(result.status, 404);
  EXPECT_EQ(result.header("content-type"), "application/json");
  EXPECT_EQ(nlohmann::json::parse(result.body, nullptr, false)["error"]["code"], "not_found") << result.body.substr(0, 200);
  const nlohmann::json status = http.get("/api/jobs/" + std::to_string(stored.job)).json();
  EXPECT_EQ(status["state"], "failed");
  EXPECT_EQ(status["error"]["code"], "damaged");
  // Not computed any more: posted again, it runs again as a new job, and its result is whole.
  const HttpAnswer again = http.post("/api/simulations", quick_simulation(0.5, 50.0));
  ASSERT_EQ(again.status, 202) << again.body.substr(0, 200);
  const std::int64_t rerun = again.json()["job"];
  EXPECT_GT(rerun, stored.job);
  ASSERT_EQ(wait_for_job(http, rerun)["state"], "done");
  EXPECT_TRUE(nlohmann::json::accept(http.get("/api/results/" + std::to_string(rerun)).body));
}

}  // namespace
}  // namespace nnm::test
