#include "server/api/modes_json.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "engine/common/errors.hpp"
#include "engine/common/number_text.hpp"
#include "engine/model/equilibrium_margins.hpp"
#include "engine/model/json_fields.hpp"
#include "server/api/model_json.hpp"
#include "server/api/setup_json.hpp"
#include "server/api/vector_json.hpp"

namespace nnm::api {
namespace {

namespace jf = json_fields;
using json = nlohmann::json;

// Columns of a matrix as a list of vectors (one per sample).
json columns_json(const Eigen::MatrixXd& m) {
  json out = json::array();
  for (Eigen::Index j = 0; j < m.cols(); ++j) out.push_back(vector_json(m.col(j)));
  return out;
}

std::vector<int> generators_from_json(const json& value, int n) {
  if (value.is_string()) {
    if (value.get<std::string>() != "all") throw InputError("generators", "must be \"all\" or a list of mode numbers");
    return {};
  }
  if (!value.is_array() || value.empty())
    throw InputError("generators", "must be a non-empty array of mode numbers, or \"all\"");
  std::vector<int> modes;
  for (std::size_t i = 0; i < value.size(); ++i) {
    const std::string path = "generators[" + std::to_string(i) + "]";
    const int k = jf::integer(value[i], path);
    if (k < 1 || k > n) throw InputError(path, "mode " + std::to_string(k) + " does not exist (1.." + std::to_string(n) + ")");
    if (std::find(modes.begin(), modes.end(), k) != modes.end())
      throw InputError(path, "mode " + std::to_string(k) + " is listed twice");
    modes.push_back(k);
  }
  std::sort(modes.begin(), modes.end());
  return modes;
}

json fourier_json(const GeneratorPoint& p) {
  return {{"period", p.fourier.period_s},
          {"mean", vector_json(p.fourier.mean_rad)},
          {"cos", columns_json(p.fourier.cos_rad)},
          {"sin", columns_json(p.fourier.sin_rad)},
          {"fit_error", p.fourier_fit_error_rad}};
}

json orbit_json(const OrbitSamples& orbit) {
  return {{"t", vector_json(orbit.t_s)},
          {"q", columns_json(orbit.q_rad)},
          {"qd", columns_json(orbit.qd_rad_s)},
          {"palm", columns_json(orbit.p_WTcp_m)}};
}

BranchPointAction branch_point_action_from_json(const json& value) {
  for (BranchPointAction action :
       {BranchPointAction::continue_through, BranchPointAction::stop, BranchPointAction::switch_branch})
    if (value.is_string() && value.get<std::string>() == branch_point_action_name(action)) return action;
  throw InputError("at_branch_point", "must be \"continue\", \"stop\" or \"switch\"");
}

void csv_header(std::ostream& out, const json& joints, std::initializer_list<const char*> signals) {
  for (const char* signal : signals)
    for (const json& joint : joints) out << "," << signal << "_" << joint.get<std::string>();
}

}  // namespace

ModesRequest modes_request_from_json(const json& body, const Robot& robot) {
  jf::require_keys_within(body, "",
                          {"model", "preset", "sigma_deg", "q_eq_deg", "theta_deg", "generators", "max_energy", "max_points",
                           "max_step", "at_branch_point"});
  ModesRequest request;
  request.setup = setup_request_from_json(body, robot);
  if (body.contains("generators")) request.generators = generators_from_json(body["generators"], robot.dof());
  if (body.contains("max_energy")) {
    request.max_energy_J = jf::positive_number(body["max_energy"], "max_energy");
    if (request.max_energy_J > kMaxModesEnergyJ)
      throw InputError("max_energy", "at most " + std::to_string(static_cast<int>(kMaxModesEnergyJ)) + " J");
    check_mode_energy(request.max_energy_J, "max_energy");
  }
  if (body.contains("max_points")) {
    request.max_points = jf::integer(body["max_points"], "max_points");
    if (request.max_points < 1) throw InputError("max_points", "must be at least 1, not " + std::to_string(request.max_points));
    if (request.max_points > kMaxModesPoints)
      throw InputError("max_points", "must be at most " + std::to_string(kMaxModesPoints));
  }
  if (body.contains("max_step")) {
    request.continuation.max_step_rad = jf::positive_number(body["max_step"], "max_step");
    if (request.continuation.max_step_rad < kMinModesStepRad || request.continuation.max_step_rad > kMaxModesStepRad)
      throw InputError("max_step", "must be " + number_text(kMinModesStepRad) + " .. " + number_text(kMaxModesStepRad) +
                                       " rad, not " + given_number_text(request.continuation.max_step_rad));
  }
  if (body.contains("at_branch_point"))
    request.continuation.at_branch_point = branch_point_action_from_json(body["at_branch_point"]);
  return request;
}

json canonical_modes_json(const ModesRequest& r, const std::string& model_id) {
  std::vector<int> generators = r.generators;
  if (generators.empty())
    for (int k = 1; k <= static_cast<int>(r.setup.sigma_rad.size()); ++k) generators.push_back(k);
  const ContinuationOptions& c = r.continuation;
  json canonical = {{"model", model_id},
          {"generators", generators},
          {"max_energy_J", r.max_energy_J},
          {"max_points", r.max_points},
          {"orbit_samples", r.orbit_samples},
          {"continuation",
           {{"seed_energy_J", c.seed_energy_J}, {"residual_tol_rad_s", c.residual_tol_rad_s},
            {"max_newton_iterations", c.max_newton_iterations},
            {"predictor_error_target_rad", c.predictor_error_target_rad}, {"min_step_factor", c.min_step_factor},
            {"max_step_factor", c.max_step_factor}, {"max_step_rad", c.max_step_rad},
            {"max_relative_step", c.max_relative_step}, {"min_step_rad", c.min_step_rad},
            {"max_arc_deviation", c.max_arc_deviation},
            {"max_turn_deg", c.max_turn_deg}, {"max_period_jump", c.max_period_jump},
            {"at_branch_point", branch_point_action_name(c.at_branch_point)}, {"rtol", c.rtol},
            {"integrator", "dop853"}}}};  // results of the CVODES shooter (before issue 10's) keep their own keys
  canonical.update(setup_json(r.setup, AngleUnit::rad));
  return canonical;
}

json generator_point_to_json(const GeneratorPoint& p) {
  json floquet = json::array();
  for (const std::complex<double>& mu : p.floquet) floquet.push_back({mu.real(), mu.imag()});
  return {{"energy", p.energy_J},
          {"q_plus", vector_json(p.q_plus_rad)},
          {"q_minus", vector_json(p.q_minus_rad)},
          {"period", p.period_s},
          {"frequency_hz", p.frequency_hz},
          {"floquet", floquet},
          {"stable", p.stable},
          {"branch_point", p.branch_point},
          {"switched_branch", p.switched_branch},
          {"max_deflection", vector_json(p.max_deflection_rad)},
          {"within_limits", p.within_limits},
          {"within_deflection_bounds", p.within_deflection_bounds}};
}

json modes_result_to_json(const ModesResult& result, const Robot& robot) {
  json out;
  json joints = json::array();
  for (const Body& body : robot.rigid.bodies) joints.push_back(body.joint_name);
  out["joints"] = joints;
  // Per joint [lower, upper] on phi = theta - q; an unbounded side (a linear spring) is null.
  json deflection_bound = json::array();
  const auto finite_or_null = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
  for (const DeflectionBound& b : result.deflection_bounds)
    deflection_bound.push_back({finite_or_null(b.lower_rad), finite_or_null(b.upper_rad)});
  out["equilibrium"] = {{"q", vector_json(result.equilibrium.q_rad)},
                        {"theta", vector_json(result.equilibrium.theta_rad)},
                        {"V", result.equilibrium.potential_J},
                        {"deflection_bound", deflection_bound}};
  out["warnings"] = warnings_json(equilibrium_margin_warnings(robot, result.deflection_bounds, result.equilibrium.q_rad,
                                                              result.equilibrium.theta_rad, "equilibrium"));
  json modes = json::array();
  for (const LinearMode& m : result.linear_modes)
    modes.push_back({{"index", m.index}, {"omega", m.omega_rad_s}, {"frequency_hz", m.frequency_hz},
                     {"shape", vector_json(m.shape)}, {"dominant_joint", m.dominant_joint}});
  out["linear_modes"] = std::move(modes);
  json generators = json::array();
  for (const GeneratorResult& g : result.generators) {
    json points = json::array(), orbits = json::array(), references = json::array();
    for (const GeneratorPoint& p : g.points) {
      points.push_back(generator_point_to_json(p));
      orbits.push_back(orbit_json(p.orbit));
      references.push_back(fourier_json(p));
    }
    // Moved, not copied: the orbits are most of a result's bytes.
    generators.push_back({{"index", g.index},
                          {"stop_reason", stop_reason_name(g.stop_reason)},
                          {"stop_detail", g.stop_detail},
                          {"points", std::move(points)},
                          {"orbits", std::move(orbits)},
                          {"fourier", {{"references", std::move(references)}}}});
  }
  out["generators"] = std::move(generators);
  out["timing"] = {{"seconds", result.seconds}, {"points", result.points}};
  out["cancelled"] = result.cancelled;
  return out;
}

std::string modes_csv(const json& result) {
  const json& joints = result.at("joints");
  std::ostringstream out;
  out << std::setprecision(12);
  out << "generator,point,energy,period,frequency_hz,stable,branch_point,switched_branch,within_limits,"
         "within_deflection_bounds";
  csv_header(out, joints, {"q_plus", "q_minus", "max_deflection"});
  out << "\n";
  for (const json& g : result.at("generators")) {
    int index = 0;
    for (const json& p : g.at("points")) {
      out << g.at("index").get<int>() << "," << index++ << "," << p.at("energy").get<double>() << ","
          << p.at("period").get<double>() << "," << p.at("frequency_hz").get<double>();
      for (const char* flag : {"stable", "branch_point", "switched_branch", "within_limits", "within_deflection_bounds"})
        out << "," << (p.at(flag).get<bool>() ? 1 : 0);
      for (const char* vector : {"q_plus", "q_minus", "max_deflection"})
        for (const json& value : p.at(vector)) out << "," << value.get<double>();
      out << "\n";
    }
  }
  return out.str();
}

std::string modes_orbits_csv(const json& result, int generator) {
  const json& joints = result.at("joints");
  std::ostringstream out;
  out << std::setprecision(12);
  out << "point,t";
  csv_header(out, joints, {"q", "qd"});
  out << ",palm_x,palm_y,palm_z\n";
  for (const json& g : result.at("generators")) {
    if (g.at("index").get<int>() != generator) continue;
    int index = 0;
    for (const json& orbit : g.at("orbits")) {
      const json& t = orbit.at("t");
      for (std::size_t j = 0; j < t.size(); ++j) {
        out << index << "," << t[j].get<double>();
        for (const char* signal : {"q", "qd"})
          for (const json& value : orbit.at(signal)[j]) out << "," << value.get<double>();
        if (orbit.at("palm").size() > j)
          for (const json& value : orbit.at("palm")[j]) out << "," << value.get<double>();
        else
          out << ",,,";
        out << "\n";
      }
      ++index;
    }
  }
  return out.str();
}

}  // namespace nnm::api
