#include "server/api/comparison_json.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "engine/common/errors.hpp"
#include "engine/model/json_fields.hpp"
#include "server/api/setup_json.hpp"
#include "server/api/simulation_json.hpp"
#include "server/api/vector_json.hpp"

namespace nnm::api {
namespace {

namespace jf = json_fields;
using json = nlohmann::json;

const char* row_title(const std::string& controller) {
  if (controller == "energy_pumping") return "Energy Pumping";
  if (controller == "esp_tracking") return "ESP tracking";
  if (controller == "non_modal") return "non-modal baseline";
  if (controller == "esp_damping_regulation") return "ESP with energy-regulating damping";
  return controller.c_str();
}

std::string cell(const json& value, int precision = 4) {
  if (value.is_null()) return "n/a";
  std::ostringstream out;
  out << std::setprecision(precision) << value.get<double>();
  return out.str();
}

}  // namespace

ComparisonRequest comparison_request_from_json(const json& body, const Robot& robot) {
  jf::require_keys_within(body, "",
                          {"model", "preset", "sigma_deg", "q_eq_deg", "theta_deg", "generator", "energy", "friction",
                           "esp_reference", "esp_reference_step", "duration", "sample_rate"});
  ComparisonRequest request;
  request.setup = setup_request_from_json(body, robot);
  request.target.generator = mode_number(jf::member(body, "", "generator"), "generator");
  request.target.energy_J = jf::positive_number(jf::member(body, "", "energy"), "energy");
  if (body.contains("friction")) {
    const std::string level = jf::text(body["friction"], "friction");
    if (level == "doubled") request.friction = FrictionLevel::doubled;
    else if (level != "baseline") throw InputError("friction", "must be \"baseline\" or \"doubled\", not \"" + level + "\"");
  }
  if (body.contains("esp_reference")) request.esp_reference = esp_reference_kind(body["esp_reference"], "esp_reference");
  if (body.contains("esp_reference_step")) {
    request.esp_reference_step_s = jf::positive_number(body["esp_reference_step"], "esp_reference_step");
    if (request.esp_reference != EspReferenceKind::seamed)  // would be ignored: the Fourier reference is not sampled
      throw InputError("esp_reference_step", "is the seamed reference's sample step: give it with esp_reference \"seamed\"");
  }
  if (body.contains("duration")) request.duration_s = jf::positive_number(body["duration"], "duration");
  if (body.contains("sample_rate")) request.sample_rate_Hz = jf::positive_number(body["sample_rate"], "sample_rate");
  return request;
}

json canonical_comparison_json(const ComparisonRequest& r, const std::string& model_id) {
  json canonical = {{"model", model_id},
          {"generator", r.target.generator},
          {"energy", r.target.energy_J},
          {"friction", friction_level_name(r.friction)},
          {"esp_reference", esp_reference_name(r.esp_reference)},
          {"esp_reference_step", r.esp_reference == EspReferenceKind::seamed ? json(r.esp_reference_step_s) : json(nullptr)},
          {"duration", r.duration_s},
          {"sample_rate", r.sample_rate_Hz},
          {"metrics", {{"settle_time", r.metric_windows.settle_time_s},
                       {"power_window", {r.metric_windows.power_start_s, r.metric_windows.power_end_s}}}}};
  canonical.update(setup_json(r.setup, AngleUnit::rad));
  return canonical;
}

json comparison_result_to_json(const ComparisonResult& result, const Robot& robot) {
  json out;
  const SimulationSetup& s = result.setup;
  out["setup"] = {{"q_eq_rad", vector_json(s.q_eq_rad)}, {"theta_0_rad", vector_json(s.theta_0_rad)},
                  {"mode", {{"generator", s.target.generator}, {"energy", s.target.energy_J},
                            {"period_s", s.target_period_s}, {"q_plus_rad", vector_json(s.q_plus_rad)},
                            {"q_minus_rad", vector_json(s.q_minus_rad)}}}};
  out["friction"] = friction_level_name(result.friction);
  out["esp_reference"] = esp_reference_name(result.esp_reference);
  out["settle_time"] = result.metric_windows.settle_time_s;
  out["power_window"] = {result.metric_windows.power_start_s, result.metric_windows.power_end_s};
  out["rows"] = json::array();
  for (const ComparisonRow& row : result.rows) {
    json r = simulation_metrics_to_json(row.metrics);
    r["controller"] = row.controller;
    r["energy_error"] = r["energy_error_ss"];
    r["stop_reason"] = stop_reason_name(row.stop_reason);
    r["seconds"] = row.wall_time_s;
    out["rows"].push_back(std::move(r));
  }
  out["timing"] = {{"seconds", result.wall_time_s}};
  out["warnings"] = simulation_warnings_json(robot);
  return out;
}

std::string comparison_csv(const json& result) {
  std::ostringstream out;
  out << std::setprecision(10);
  out << "controller,distance_to_mode,palm_var_x,palm_var_y,mechanical_power,energy_error,stop_reason\n";
  const auto value = [&](const json& v) {
    if (!v.is_null()) out << v.get<double>();
  };
  for (const json& row : result.at("rows")) {
    out << row.at("controller").get<std::string>() << ",";
    value(row.at("distance_to_mode"));
    out << ",";
    value(row.at("palm_var_xy")[0]);
    out << ",";
    value(row.at("palm_var_xy")[1]);
    out << ",";
    value(row.at("mechanical_power"));
    out << ",";
    value(row.at("energy_error"));
    out << "," << row.at("stop_reason").get<std::string>() << "\n";
  }
  return out.str();
}

std::string comparison_markdown(const json& result) {
  std::ostringstream out;
  const json& mode = result.at("setup").at("mode");
  const json& window = result.at("power_window");
  out << "Generator " << mode.at("generator").get<int>() << " at " << cell(mode.at("energy")) << " J (period "
      << cell(mode.at("period_s")) << " s), friction " << result.at("friction").get<std::string>()
      << ", ESP reference " << result.value("esp_reference", "fourier") << "\n\n";  // results stored before it: fourier
  out << "| controller | distance to mode [rad] | palm Var(x) [m^2] | palm Var(y) [m^2] | mechanical power W [W], t = "
      << cell(window[0]) << ".." << cell(window[1]) << " s | energy error RMS [J], t >= " << cell(result.at("settle_time"))
      << " s |\n";
  out << "|---|---|---|---|---|---|\n";
  for (const json& row : result.at("rows")) {
    const std::string stop = row.at("stop_reason").get<std::string>();
    // A run that stopped early has no steady state: say why beside its n/a cells.
    out << "| " << row_title(row.at("controller").get<std::string>()) << (stop == "completed" ? "" : " (stopped: " + stop + ")")
        << " | " << cell(row.at("distance_to_mode"))
        << " | " << cell(row.at("palm_var_xy")[0]) << " | " << cell(row.at("palm_var_xy")[1]) << " | "
        << cell(row.at("mechanical_power")) << " | " << cell(row.at("energy_error")) << " |\n";
  }
  return out.str();
}

}  // namespace nnm::api
