// POST /api/linear_modes (docs/api.md): the equilibrium and linear modes of a setup, answered at once from the
// blocking pool, never a job: its answer against the engine's own equilibrium and linear modes, its errors against
// the modes request's, and that it is answered while every job worker is busy.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "engine/modes/equilibrium.hpp"
#include "engine/modes/linear_modes.hpp"
#include "engine/modes/locked_motor_arm.hpp"
#include "tests/server/support/api_helpers.hpp"
#include "tests/server/support/server_process.hpp"
#include "tests/support/david_arm.hpp"

namespace nnm::test {
namespace {

using json = nlohmann::json;
constexpr double kRadPerDeg = std::numbers::pi / 180.0;

Eigen::VectorXd radians(std::initializer_list<double> degrees) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(degrees.size()));
  Eigen::Index i = 0;
  for (double d : degrees) out(i++) = d * kRadPerDeg;
  return out;
}

Eigen::VectorXd vector_of(const json& values) {
  const std::vector<double> v = values.get<std::vector<double>>();
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

// The engine's answer for the same setup, computed here from its equilibrium and linear_modes functions.
struct EngineLinearModes {
  Equilibrium equilibrium;
  std::vector<LinearMode> modes;
  Eigen::Vector3d p_WTcp_m;
};

EngineLinearModes engine_linear_modes(const Eigen::VectorXd& sigma_rad, const Eigen::VectorXd& q_eq_rad,
                                      const Eigen::VectorXd& theta_rad) {
  const auto arm = std::make_shared<const ElasticArm>(make_elastic_arm(david_arm(), sigma_rad));
  EngineLinearModes out;
  out.equilibrium = q_eq_rad.size() ? equilibrium_from_link(*arm, q_eq_rad) : equilibrium_from_motors(*arm, theta_rad);
  LockedMotorArm system(arm, out.equilibrium.theta_rad);
  out.modes = linear_modes(system, out.equilibrium.q_rad);
  out.p_WTcp_m = *system.tcp_position(out.equilibrium.q_rad);
  return out;
}

// The same code on the same machine, and JSON carries doubles exactly (17 significant digits): only the order of
// floating-point operations between the two builds could differ, far below 1e-9 of any of these values.
constexpr double kSameComputation = 1e-9;

void expect_answer_is_engines(const json& answer, const EngineLinearModes& engine) {
  EXPECT_LT((vector_of(answer["equilibrium"]["q"]) - engine.equilibrium.q_rad).norm(), kSameComputation);
  EXPECT_LT((vector_of(answer["equilibrium"]["theta"]) - engine.equilibrium.theta_rad).norm(), kSameComputation);
  EXPECT_NEAR(answer["equilibrium"]["V"].get<double>(), engine.equilibrium.potential_J, kSameComputation);
  ASSERT_EQ(answer["linear_modes"].size(), engine.modes.size());
  for (std::size_t k = 0; k < engine.modes.size(); ++k) {
    const json& mode = answer["linear_modes"][k];
    EXPECT_EQ(mode["index"], engine.modes[k].index);
    EXPECT_NEAR(mode["frequency_hz"].get<double>(), engine.modes[k].frequency_hz, kSameComputation * engine.modes[k].frequency_hz);
    EXPECT_NEAR(mode["omega"].get<double>(), engine.modes[k].omega_rad_s, kSameComputation * engine.modes[k].omega_rad_s);
    EXPECT_LT((vector_of(mode["shape"]) - engine.modes[k].shape).norm(), kSameComputation);
    EXPECT_EQ(mode["dominant_joint"], engine.modes[k].dominant_joint);
  }
  EXPECT_LT((vector_of(answer["p_WTcp_m"]) - engine.p_WTcp_m).norm(), kSameComputation);
}

class LinearModesApi : public ::testing::Test {
 protected:
  // One job worker, so that two long jobs fill it and the queue.
  static void SetUpTestSuite() { server_ = new ServerProcess(scratch_dir("linear_modes"), {"--workers", "1", "--max-duration", "600000"}); }
  static void TearDownTestSuite() {
    delete server_;
    server_ = nullptr;
  }
  static unsigned short port() { return server_->port(); }
  static inline ServerProcess* server_ = nullptr;
};

TEST_F(LinearModesApi, AnswersTheEnginesEquilibriumAndLinearModesWithoutAJob) {
  HttpClient http(port());
  const json by_link = {{"model", "david_arm"}, {"sigma_deg", {5, 6, 7, 8}}, {"q_eq_deg", {-20, 5, 10, 70}}};
  const HttpAnswer link = http.post("/api/linear_modes", by_link);
  ASSERT_EQ(link.status, 200) << link.body;
  expect_answer_is_engines(link.json(), engine_linear_modes(radians({5, 6, 7, 8}), radians({-20, 5, 10, 70}), {}));
  EXPECT_EQ(link.json()["joints"][3], "elbow");

  const json by_motors = {{"model", "david_arm"}, {"sigma_deg", 4}, {"theta_deg", {-27, 10, 7, 81}}};
  const HttpAnswer motors = http.post("/api/linear_modes", by_motors);
  ASSERT_EQ(motors.status, 200) << motors.body;
  expect_answer_is_engines(motors.json(), engine_linear_modes(radians({4, 4, 4, 4}), {}, radians({-27, 10, 7, 81})));

  // another sigma is another answer (nothing cached across setups), and a preset is its values
  const Preset& preset = david_arm().preset("candidate 1");
  const HttpAnswer by_preset = http.post("/api/linear_modes", {{"model", "david_arm"}, {"preset", "candidate 1"}});
  ASSERT_EQ(by_preset.status, 200) << by_preset.body;
  expect_answer_is_engines(by_preset.json(), engine_linear_modes(preset.sigma_rad, preset.q_eq_rad, {}));

  // no job: nothing listed, nothing queued
  EXPECT_TRUE(http.get("/api/jobs").json()["jobs"].empty());
  EXPECT_EQ(http.get("/api/health").json()["jobs"]["queued"], 0);
}

TEST_F(LinearModesApi, RefusesWhatTheModesRequestRefusesNamingTheSameField) {
  HttpClient http(port());
  const json good = {{"model", "david_arm"}, {"sigma_deg", 5}, {"q_eq_deg", {-26, 9, 7.5, 79}}};
  const auto with = [&](const char* key, json value) {
    json body = good;
    body[key] = std::move(value);
    return body;
  };
  json no_equilibrium = good;
  no_equilibrium.erase("q_eq_deg");
  const std::vector<json> bad = {
      with("sigma_deg", 12),                   // beyond the FSJ's 0 .. 10 deg
      with("sigma_deg", {5, 5, 5}),            // one per joint is four
      with("q_eq_deg", {-26, 9, 7.5, 200}),    // the elbow beyond its joint limit
      with("q_eq_deg", {-26, 9, "x", 79}),     // not a number
      with("preset", "candidate 1"),           // a preset and values
      with("model", "no_such_arm"),
      no_equilibrium,
  };
  for (const json& body : bad) {
    const HttpAnswer modes = http.post("/api/modes", body), linear = http.post("/api/linear_modes", body);
    EXPECT_GE(linear.status, 400) << body.dump();
    EXPECT_EQ(linear.status, modes.status) << body.dump() << "\n" << linear.body;
    const json modes_error = json::parse(modes.body, nullptr, false), linear_error = json::parse(linear.body, nullptr, false);
    ASSERT_TRUE(linear_error.contains("error")) << linear.body;
    EXPECT_EQ(linear_error["error"]["field"], modes_error["error"]["field"]) << body.dump();
    EXPECT_EQ(linear_error["error"]["code"], modes_error["error"]["code"]) << body.dump();
  }
  const HttpAnswer sigma = http.post("/api/linear_modes", with("sigma_deg", 12));
  EXPECT_EQ(sigma.status, 422);
  EXPECT_EQ(sigma.json()["error"]["field"], "sigma_deg");
  const HttpAnswer elbow = http.post("/api/linear_modes", with("q_eq_deg", {-26, 9, 7.5, 200}));
  EXPECT_EQ(elbow.status, 422);
  EXPECT_EQ(elbow.json()["error"]["field"].get<std::string>().substr(0, 8), "q_eq_deg") << elbow.body;
  // a modes-only field is refused, not ignored: it would change nothing here
  const HttpAnswer generators = http.post("/api/linear_modes", with("generators", "all"));
  EXPECT_EQ(generators.status, 400);
  EXPECT_EQ(generators.json()["error"]["field"], "generators");
  EXPECT_TRUE(http.get("/api/jobs").json()["jobs"].empty()) << "a refused request left a job";
}

TEST_F(LinearModesApi, IsAnsweredWhileTheJobWorkerIsBusyAndTheQueueWaits) {
  HttpClient http(port());
  const std::int64_t running = http.post("/api/simulations", long_simulation()).json()["job"];
  const std::int64_t queued = http.post("/api/simulations", long_simulation(95.0001)).json()["job"];
  ASSERT_EQ(wait_for_job(http, running, "running")["state"], "running");
  ASSERT_EQ(http.get("/api/jobs/" + std::to_string(queued)).json()["state"], "queued");
  const HttpAnswer answer = http.post("/api/linear_modes", {{"model", "david_arm"}, {"preset", "candidate 2"}});
  EXPECT_EQ(answer.status, 200) << answer.body;
  EXPECT_EQ(answer.json()["linear_modes"].size(), 4u);
  // the answer did not wait for either job: the first still runs, the second still waits behind it
  EXPECT_EQ(http.get("/api/jobs/" + std::to_string(running)).json()["state"], "running");
  EXPECT_EQ(http.get("/api/jobs/" + std::to_string(queued)).json()["state"], "queued");
  for (const std::int64_t job : {queued, running}) EXPECT_EQ(http.del("/api/jobs/" + std::to_string(job)).status, 200);
}

}  // namespace
}  // namespace nnm::test
