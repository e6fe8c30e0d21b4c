#include "server/api/design_json.hpp"

#include <iomanip>
#include <sstream>
#include <string>

#include "engine/common/angles.hpp"
#include "engine/common/errors.hpp"
#include "engine/model/json_fields.hpp"
#include "server/api/setup_json.hpp"
#include "server/api/simulation_json.hpp"

namespace nnm::api {
namespace {

namespace jf = json_fields;
using json = nlohmann::json;

// A number (fixed) or a range [lo, hi], in degrees, as radians.
DesignInterval interval_deg(const json& value, const std::string& path) {
  if (value.is_number()) {
    const double x = kRadPerDeg * jf::number(value, path);
    return {x, x};
  }
  if (!value.is_array() || value.size() != 2) throw InputError(path, "must be a number or a range [lo, hi]");
  return {kRadPerDeg * jf::number(value[0], jf::indexed(path, 0)),
          kRadPerDeg * jf::number(value[1], jf::indexed(path, 1))};
}

// One number or range per joint.
std::vector<DesignInterval> per_joint_deg(const json& value, const std::string& path, int n) {
  if (!value.is_array() || static_cast<int>(value.size()) != n)
    throw InputError(path, "must be an array of " + std::to_string(n) + " numbers or ranges [lo, hi], one per joint");
  std::vector<DesignInterval> out;
  for (std::size_t i = 0; i < value.size(); ++i) out.push_back(interval_deg(value[i], jf::indexed(path, i)));
  return out;
}

void read_sigma(const json& body, const Robot& robot, DesignSpace& space) {
  const int n = robot.dof();
  if (!body.contains("sigma_deg")) {
    for (int i = 0; i < n; ++i) space.sigma_rad.push_back({robot.sigma_default_rad(i), robot.sigma_default_rad(i)});
    return;
  }
  const json& sigma = body["sigma_deg"];
  // A number or two numbers: one value or range for all joints; otherwise one entry per joint.
  const bool shared = sigma.is_number() || (sigma.is_array() && sigma.size() == 2 && sigma[0].is_number() && sigma[1].is_number());
  if (shared) {
    space.sigma_shared = true;
    space.sigma_rad.assign(n, interval_deg(sigma, "sigma_deg"));
  } else {
    space.sigma_rad = per_joint_deg(sigma, "sigma_deg", n);
  }
}

void read_equilibrium(const json& body, const Robot& robot, DesignSpace& space) {
  if (body.contains("q_eq_deg") == body.contains("theta_deg"))
    throw InputError("q_eq_deg", "give exactly one of q_eq_deg and theta_deg");
  space.equilibrium = body.contains("q_eq_deg") ? DesignEquilibrium::link : DesignEquilibrium::motors;
  const char* key = body.contains("q_eq_deg") ? "q_eq_deg" : "theta_deg";
  space.equilibrium_rad = per_joint_deg(body[key], key, robot.dof());
}

std::vector<int> generators(const json& value, const std::string& path) {
  if (value.is_string() && value.get<std::string>() == "all") return {};
  if (!value.is_array() || value.empty()) throw InputError(path, "must be \"all\" or a non-empty array of mode numbers");
  std::vector<int> out;
  for (std::size_t i = 0; i < value.size(); ++i) {
    const int k = mode_number(value[i], jf::indexed(path, i));
    if (std::find(out.begin(), out.end(), k) != out.end())
      throw InputError(jf::indexed(path, i), "mode " + std::to_string(k) + " is listed twice");
    out.push_back(k);
  }
  std::sort(out.begin(), out.end());
  return out;
}

DesignWeights weights(const json& value, const std::string& path) {
  jf::require_keys_within(value, path, {"frequency", "direction", "stroke", "straightness", "stable"});
  DesignWeights w;
  for (auto [key, field] : {std::pair{"frequency", &w.frequency}, {"direction", &w.direction}, {"stroke", &w.stroke},
                            {"straightness", &w.straightness}, {"stable", &w.stable}})
    if (value.contains(key)) *field = jf::number(value[key], jf::join(path, key));
  return w;
}

DesignTarget target(const json& value) {
  const std::string path = "target";
  jf::require_keys_within(value, path,
                          {"energy", "frequency_hz", "palm_direction", "min_stroke_m", "stable", "generators", "weights"});
  DesignTarget t;
  t.energy_J = jf::positive_number(jf::member(value, path, "energy"), "target.energy");
  if (value.contains("frequency_hz")) t.frequency_hz = jf::positive_number(value["frequency_hz"], "target.frequency_hz");
  if (value.contains("palm_direction"))
    t.palm_direction_W = Eigen::Vector3d(jf::number_array(value["palm_direction"], "target.palm_direction", 3));
  if (value.contains("min_stroke_m")) t.min_stroke_m = jf::positive_number(value["min_stroke_m"], "target.min_stroke_m");
  if (value.contains("stable")) {
    if (!value["stable"].is_boolean()) throw InputError("target.stable", "must be true or false");
    t.stable = value["stable"].get<bool>();
  }
  if (value.contains("generators")) t.generators = generators(value["generators"], "target.generators");
  if (value.contains("weights")) t.weights = weights(value["weights"], "target.weights");
  return t;
}

// An integer option within [lowest, highest].
void read_count(const json& body, const char* key, int lowest, int highest, int& out) {
  if (!body.contains(key)) return;
  out = jf::integer(body[key], key);
  if (out < lowest || out > highest)
    throw InputError(key, "must be " + std::to_string(lowest) + ".." + std::to_string(highest));
}

// "grid": [n] or [n1, n2]; counts and their match with the ranged variables are checked by validate_design_spec.
// A sweep has no search: the search's own options are refused, not ignored.
std::vector<int> grid(const json& body) {
  const json& value = body["grid"];
  if (!value.is_array() || value.empty()) throw InputError("grid", "must be an array [n] or [n1, n2] of point counts");
  for (const char* key : {"samples", "refine", "continued", "polish_evaluations"})
    if (body.contains(key)) throw InputError(key, "is not an option of a grid sweep (which evaluates every grid point)");
  std::vector<int> out;
  for (std::size_t i = 0; i < value.size(); ++i) out.push_back(jf::integer(value[i], jf::indexed("grid", i)));
  return out;
}

}  // namespace

DesignSpec design_spec_from_json(const json& body, const Robot& robot) {
  jf::require_keys_within(body, "",
                          {"model", "sigma_deg", "q_eq_deg", "theta_deg", "target", "samples", "continued", "refine",
                           "candidates", "polish_evaluations", "seed", "threads", "grid"});
  DesignSpec spec;
  read_sigma(body, robot, spec.space);
  read_equilibrium(body, robot, spec.space);
  spec.target = target(jf::member(body, "", "target"));
  read_count(body, "samples", 1, kMaxDesignSamples, spec.samples);
  read_count(body, "continued", 1, kMaxDesignSamples, spec.continued);  // left out: automatic
  read_count(body, "refine", 0, kMaxDesignSamples, spec.refine);
  read_count(body, "candidates", 1, kMaxDesignSamples, spec.candidates);
  read_count(body, "polish_evaluations", 0, kMaxDesignPolishEvaluations, spec.polish_evaluations);
  read_count(body, "threads", 0, 1024, spec.threads);
  int seed = static_cast<int>(spec.seed);
  read_count(body, "seed", 0, std::numeric_limits<int>::max(), seed);
  spec.seed = static_cast<std::uint32_t>(seed);
  if (body.contains("grid")) spec.grid = grid(body);
  validate_design_spec(robot, spec);
  return spec;
}

namespace {

// The setup as searched, with both q_eq and theta once its equilibrium was found.
json sample_setup_json(const DesignSetup& setup) {
  SetupRequest shown = setup.request;
  if (setup.equilibrium) shown.q_eq_rad = setup.equilibrium->q_rad, shown.theta_rad = setup.equilibrium->theta_rad;
  return setup_json(shown, AngleUnit::deg);
}

json evaluation_json(const DesignEvaluation& e) {
  const DesignTerms& t = e.terms;
  return {{"generator", e.generator},
          {"energy", e.energy_J},
          {"frequency_hz", e.frequency_hz},
          {"palm_direction", {e.palm_direction_W.x(), e.palm_direction_W.y(), e.palm_direction_W.z()}},
          {"direction_error_deg", e.direction_error_deg},
          {"stroke_m", e.stroke_m},
          {"straightness", e.straightness},
          {"stable", e.stable},
          {"score", e.score},
          {"terms", {{"frequency", t.frequency}, {"direction_rad", t.direction_rad}, {"stroke", t.stroke},
                     {"straightness", t.straightness}, {"stable", t.stable}}}};
}

}  // namespace

json design_sample_to_json(const DesignSample& s) {
  json out = sample_setup_json(s.setup);
  out["index"] = s.index;
  out["continued"] = s.continued;
  out["screen"] = s.screen ? evaluation_json(*s.screen) : json(nullptr);
  out["mode"] = s.mode ? evaluation_json(*s.mode) : json(nullptr);
  out["failure"] = s.failure;
  if (!s.grid_index.empty()) out["grid_index"] = s.grid_index;
  return out;
}

json design_candidate_to_json(const DesignSample& candidate) {
  json out = evaluation_json(candidate.mode.value());
  out.update(sample_setup_json(candidate.setup));
  out["index"] = candidate.index;
  return out;
}

json design_result_to_json(const DesignResult& result, const Robot& robot) {
  json joints = json::array();
  for (const Body& body : robot.rigid.bodies) joints.push_back(body.joint_name);
  json candidates = json::array(), samples = json::array();
  for (const DesignSample& c : result.candidates) candidates.push_back(design_candidate_to_json(c));
  for (const DesignSample& s : result.samples) samples.push_back(design_sample_to_json(s));
  return {{"joints", joints},
          {"found", !result.candidates.empty()},
          {"message", result.failure},
          {"candidates", candidates},
          {"samples", samples},
          {"timing", {{"seconds", result.seconds}, {"evaluations", result.evaluations}, {"processes", result.processes}}},
          {"cancelled", result.cancelled}};
}

namespace {

json intervals_json(const std::vector<DesignInterval>& intervals) {
  json out = json::array();
  for (const DesignInterval& r : intervals) out.push_back({r.lower, r.upper});
  return out;
}

json optional_json(const auto& value) { return value ? json(*value) : json(nullptr); }

}  // namespace

json canonical_design_json(const DesignSpec& spec, const std::string& model_id) {
  const DesignTarget& t = spec.target;
  const DesignWeights& w = t.weights;
  const json direction = t.palm_direction_W ? json({t.palm_direction_W->x(), t.palm_direction_W->y(), t.palm_direction_W->z()})
                                            : json(nullptr);
  json canonical = {{"model", model_id},
          {"sigma_rad", intervals_json(spec.space.sigma_rad)},
          {"sigma_shared", spec.space.sigma_shared},
          {spec.space.equilibrium == DesignEquilibrium::link ? "q_eq_rad" : "theta_rad", intervals_json(spec.space.equilibrium_rad)},
          {"target", {{"energy_J", t.energy_J}, {"frequency_hz", optional_json(t.frequency_hz)}, {"palm_direction", direction},
                      {"min_stroke_m", optional_json(t.min_stroke_m)}, {"stable", optional_json(t.stable)},
                      {"generators", t.generators},
                      {"weights", {{"frequency", w.frequency}, {"direction", w.direction}, {"stroke", w.stroke},
                                   {"straightness", w.straightness}, {"stable", w.stable}}}}},
          {"samples", spec.samples}, {"continued", continued_count(spec)}, {"refine", spec.refine},
          {"candidates", spec.candidates}, {"polish_evaluations", spec.polish_evaluations}, {"seed", spec.seed}};
  // Only with a grid: the keys of a search stay those of the results stored before grids existed.
  if (!spec.grid.empty()) canonical["grid"] = spec.grid;
  return canonical;
}

namespace {

constexpr const char* kCsvNumbers[] = {"energy", "frequency_hz", "direction_error_deg", "stroke_m", "straightness"};
constexpr const char* kCsvSetup[] = {"sigma_deg", "q_eq_deg", "theta_deg"};

void csv_header(std::ostream& out, const json& joints) {
  out << "index,generator";
  for (const char* number : kCsvNumbers) out << "," << number;
  out << ",stable,score";
  for (const char* vector : kCsvSetup)
    for (const json& joint : joints) out << "," << vector << "_" << joint.get<std::string>();
  out << "\n";
}

void cell(std::ostream& out, const json& number) {
  out << ",";
  if (!number.is_null()) out << number.get<double>();
}

// index, the evaluation's numbers (empty cells when it is null) and the setup's angles (empty when not found).
void csv_row(std::ostream& out, int index, const json& evaluation, const json& setup, std::size_t joints) {
  out << index << ",";
  if (!evaluation.is_null()) out << evaluation.at("generator").get<int>();
  for (const char* number : kCsvNumbers) cell(out, evaluation.is_null() ? json() : evaluation.at(number));
  out << ",";
  if (!evaluation.is_null()) out << (evaluation.at("stable").get<bool>() ? 1 : 0);
  cell(out, evaluation.is_null() ? json() : evaluation.at("score"));
  for (const char* vector : kCsvSetup)
    for (std::size_t k = 0; k < joints; ++k) cell(out, setup.at(vector).is_null() ? json() : setup.at(vector).at(k));
  out << "\n";
}

bool is_grid(const json& result) {
  const json& samples = result.at("samples");
  return !samples.empty() && samples.front().contains("grid_index");
}

}  // namespace

std::string design_csv(const json& result) {
  const json& joints = result.at("joints");
  std::ostringstream out;
  out << std::setprecision(12);
  if (!is_grid(result)) {
    out << "rank,";
    csv_header(out, joints);
    int rank = 1;
    for (const json& c : result.at("candidates")) {
      out << rank++ << ",";
      csv_row(out, c.at("index").get<int>(), c, c, joints.size());
    }
    return out.str();
  }
  out << (result.at("samples").front().at("grid_index").size() == 2 ? "grid_i,grid_j," : "grid_i,");
  csv_header(out, joints);
  for (const json& s : result.at("samples")) {
    for (const json& i : s.at("grid_index")) out << i.get<int>() << ",";
    csv_row(out, s.at("index").get<int>(), s.at("mode"), s, joints.size());
  }
  return out.str();
}

}  // namespace nnm::api
