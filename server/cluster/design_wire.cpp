#include "server/cluster/design_wire.hpp"

#include <limits>
#include <stdexcept>

#include "server/api/vector_json.hpp"

namespace nnm::cluster {
namespace {

using api::vector_json;
using json = nlohmann::json;

// A NaN is written as null; read back as NaN.
double number(const json& value) {
  return value.is_null() ? std::numeric_limits<double>::quiet_NaN() : value.get<double>();
}

Eigen::VectorXd vector_from(const json& value) {
  Eigen::VectorXd v(value.size());
  for (std::size_t i = 0; i < value.size(); ++i) v(static_cast<Eigen::Index>(i)) = number(value[i]);
  return v;
}

json evaluation_json(const DesignEvaluation& e) {
  const DesignTerms& t = e.terms;
  return {{"generator", e.generator}, {"nonlinear", e.nonlinear}, {"energy_J", e.energy_J},
          {"frequency_hz", e.frequency_hz}, {"palm_direction_W", vector_json(e.palm_direction_W)},
          {"direction_error_deg", e.direction_error_deg}, {"stroke_m", e.stroke_m}, {"straightness", e.straightness},
          {"stable", e.stable}, {"terms", {t.frequency, t.direction_rad, t.stroke, t.straightness, t.stable}},
          {"score", e.score}};
}

DesignEvaluation evaluation_from(const json& j) {
  DesignEvaluation e;
  e.generator = j.at("generator").get<int>();
  e.nonlinear = j.at("nonlinear").get<bool>();
  e.energy_J = number(j.at("energy_J"));
  e.frequency_hz = number(j.at("frequency_hz"));
  e.palm_direction_W = vector_from(j.at("palm_direction_W"));
  e.direction_error_deg = number(j.at("direction_error_deg"));
  e.stroke_m = number(j.at("stroke_m"));
  e.straightness = number(j.at("straightness"));
  e.stable = j.at("stable").get<bool>();
  const json& t = j.at("terms");
  e.terms = {number(t[0]), number(t[1]), number(t[2]), number(t[3]), number(t[4])};
  e.score = number(j.at("score"));
  return e;
}

json optional_evaluation(const std::optional<DesignEvaluation>& e) { return e ? evaluation_json(*e) : json(nullptr); }

json optional_vector(const std::optional<Eigen::VectorXd>& v) { return v ? vector_json(*v) : json(nullptr); }

std::optional<Eigen::VectorXd> optional_vector_from(const json& j) {
  if (j.is_null()) return std::nullopt;
  return vector_from(j);
}

json optional_equilibrium(const std::optional<Equilibrium>& eq) {
  if (!eq) return nullptr;
  return {{"q_rad", vector_json(eq->q_rad)}, {"theta_rad", vector_json(eq->theta_rad)}, {"potential_J", eq->potential_J}};
}

std::optional<Equilibrium> optional_equilibrium_from(const json& j) {
  if (j.is_null()) return std::nullopt;
  return Equilibrium{vector_from(j.at("q_rad")), vector_from(j.at("theta_rad")), number(j.at("potential_J"))};
}

std::optional<DesignEvaluation> optional_evaluation_from(const json& j) {
  if (j.is_null()) return std::nullopt;
  return evaluation_from(j);
}

json sample_json(const DesignSample& s) {
  const SetupRequest& r = s.setup.request;
  return {{"index", s.index}, {"grid_index", s.grid_index},
          {"sigma_rad", vector_json(r.sigma_rad)}, {"q_eq_rad", optional_vector(r.q_eq_rad)},
          {"theta_rad", optional_vector(r.theta_rad)}, {"equilibrium", optional_equilibrium(s.setup.equilibrium)},
          {"screen", optional_evaluation(s.screen)},
          {"continued", s.continued}, {"mode", optional_evaluation(s.mode)}, {"failure", s.failure}};
}

DesignSample sample_from(const json& j) {
  DesignSample s;
  s.index = j.at("index").get<int>();
  s.grid_index = j.at("grid_index").get<std::vector<int>>();
  s.setup.request.sigma_rad = vector_from(j.at("sigma_rad"));
  s.setup.request.q_eq_rad = optional_vector_from(j.at("q_eq_rad"));
  s.setup.request.theta_rad = optional_vector_from(j.at("theta_rad"));
  s.setup.equilibrium = optional_equilibrium_from(j.at("equilibrium"));
  s.screen = optional_evaluation_from(j.at("screen"));
  s.continued = j.at("continued").get<bool>();
  s.mode = optional_evaluation_from(j.at("mode"));
  s.failure = j.at("failure").get<std::string>();
  return s;
}

const char* kind_name(DesignTask::Kind kind) {
  switch (kind) {
    case DesignTask::Kind::screen: return "screen";
    case DesignTask::Kind::continuation: return "continuation";
    case DesignTask::Kind::probe: return "probe";
    case DesignTask::Kind::polish: return "polish";
  }
  return "";
}

DesignTask::Kind kind_from(const std::string& name) {
  if (name == "screen") return DesignTask::Kind::screen;
  if (name == "continuation") return DesignTask::Kind::continuation;
  if (name == "probe") return DesignTask::Kind::probe;
  if (name == "polish") return DesignTask::Kind::polish;
  throw std::runtime_error("design task of unknown kind '" + name + "'");
}

}  // namespace

std::string task_to_wire(const DesignTask& task) {
  json probes = json::array();
  for (const DesignSample& s : task.probes) probes.push_back(sample_json(s));
  return json{{"kind", kind_name(task.kind)}, {"number", task.number}, {"sample", sample_json(task.sample)},
              {"first_index", task.first_index}, {"evaluation", task.evaluation}, {"probes", probes}}
      .dump();
}

DesignTask task_from_wire(const std::string& text) {
  const json j = json::parse(text);
  DesignTask task{kind_from(j.at("kind").get<std::string>()), j.at("number").get<int>(), sample_from(j.at("sample")),
                  j.at("first_index").get<int>(), j.at("evaluation").get<int>(), {}};
  for (const json& s : j.at("probes")) task.probes.push_back(sample_from(s));
  return task;
}

std::string outcome_to_wire(const TaskOutcome& outcome) {
  json samples = json::array();
  for (const DesignSample& s : outcome.samples) samples.push_back(sample_json(s));
  return json{{"number", outcome.number}, {"samples", samples}}.dump();
}

TaskOutcome outcome_from_wire(const std::string& text) {
  const json j = json::parse(text);
  TaskOutcome outcome{j.at("number").get<int>(), {}};
  for (const json& s : j.at("samples")) outcome.samples.push_back(sample_from(s));
  return outcome;
}

}  // namespace nnm::cluster
