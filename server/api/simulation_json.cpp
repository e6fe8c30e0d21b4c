#include "server/api/simulation_json.hpp"

#include <cmath>
#include <iomanip>
#include <limits>
#include <optional>
#include <sstream>
#include <type_traits>
#include <utility>
#include <variant>

#include "engine/common/angles.hpp"
#include "engine/common/errors.hpp"
#include "engine/common/given_text.hpp"
#include "engine/model/json_fields.hpp"
#include "server/api/model_json.hpp"
#include "server/api/setup_json.hpp"
#include "server/api/vector_json.hpp"

namespace nnm::api {
namespace {

namespace jf = json_fields;
using json = nlohmann::json;

// An optional member read by `read`, or the fallback.
template <class Read, class T>
T optional_member(const json& object, const std::string& path, const char* key, Read read, T fallback) {
  const auto found = object.find(key);
  if (found == object.end()) return fallback;
  return read(*found, jf::join(path, key));
}

double number_or(const json& object, const std::string& path, const char* key, double fallback) {
  return optional_member(object, path, key, [](const json& v, const std::string& p) { return jf::number(v, p); },
                         fallback);
}

double positive_or(const json& object, const std::string& path, const char* key, double fallback) {
  return optional_member(object, path, key,
                         [](const json& v, const std::string& p) { return jf::positive_number(v, p); }, fallback);
}

// A positive number at key, or nullopt when the key is absent (the engine then derives a default).
std::optional<double> optional_positive(const json& object, const std::string& path, const char* key) {
  const auto read = [](const json& v, const std::string& p) { return std::optional<double>(jf::positive_number(v, p)); };
  return optional_member(object, path, key, read, std::optional<double>());
}

json value_or_null(const std::optional<double>& x) { return x ? json(*x) : json(nullptr); }

double non_negative_or(const json& object, const std::string& path, const char* key, double fallback) {
  const double x = number_or(object, path, key, fallback);
  if (x < 0.0) throw InputError(jf::join(path, key), "must not be negative");
  return x;
}

bool bool_or(const json& object, const std::string& path, const char* key, bool fallback) {
  return optional_member(object, path, key,
                         [](const json& v, const std::string& p) {
                           if (!v.is_boolean()) throw InputError(p, "must be a boolean");
                           return v.get<bool>();
                         },
                         fallback);
}

// A non-negative number for every joint, or one per joint; empty when absent.
std::vector<double> joint_gains_or_empty(const json& object, const std::string& path, const char* key, int n) {
  const auto found = object.find(key);
  if (found == object.end()) return {};
  const Eigen::VectorXd gains = jf::scalar_or_array(*found, jf::join(path, key), n);
  if ((gains.array() < 0.0).any()) throw InputError(jf::join(path, key), "must not be negative");
  return std::vector<double>(gains.data(), gains.data() + n);
}

}  // namespace

int mode_number(const json& value, const std::string& path) {
  const int k = jf::integer(value, path);
  if (k < 1) throw InputError(path, "must be a mode number >= 1");
  return k;
}

namespace {

ModeTarget mode_target(const json& value, const std::string& path) {
  jf::require_keys_within(value, path, {"generator", "energy"});
  return {mode_number(jf::member(value, path, "generator"), jf::join(path, "generator")),
          jf::positive_number(jf::member(value, path, "energy"), jf::join(path, "energy"))};
}

MotorHoldKind motor_hold_or(const json& object, const std::string& path, MotorHoldKind fallback) {
  const auto found = object.find("motor_hold");
  if (found == object.end()) return fallback;
  const std::string text = jf::text(*found, jf::join(path, "motor_hold"));
  if (text == "locked") return MotorHoldKind::locked;
  if (text == "pd") return MotorHoldKind::pd;
  throw InputError(jf::join(path, "motor_hold"), "must be \"locked\" or \"pd\", not \"" + text + "\"");
}

}  // namespace

EspReferenceKind esp_reference_kind(const json& value, const std::string& path) {
  const std::string text = jf::text(value, path);
  if (text == esp_reference_name(EspReferenceKind::fourier)) return EspReferenceKind::fourier;
  if (text == esp_reference_name(EspReferenceKind::seamed)) return EspReferenceKind::seamed;
  throw InputError(path, "must be \"fourier\" or \"seamed\", not \"" + text + "\"");
}

namespace {

EspReferenceKind esp_reference_or(const json& object, const std::string& path, EspReferenceKind fallback) {
  return optional_member(object, path, "reference", esp_reference_kind, fallback);
}

EspGains esp_gains(const json& object, const std::string& path) {
  EspGains gains;
  gains.link_damping_Nms_rad = non_negative_or(object, path, "D", gains.link_damping_Nms_rad);
  gains.motor_stiffness_Nm_rad = non_negative_or(object, path, "K_theta", gains.motor_stiffness_Nm_rad);
  gains.motor_damping_Nms_rad = non_negative_or(object, path, "D_theta", gains.motor_damping_Nms_rad);
  gains.compensate_friction = bool_or(object, path, "compensate_friction", gains.compensate_friction);
  return gains;
}

// {"target": [x, y, z] m (base frame; projected onto the plate), "gain": 0.5}.
StrikeLearningParams strike_learning_params(const json& value, const std::string& path) {
  if (!value.is_object()) throw InputError(path, "must be a JSON object {\"target\": [x, y, z], \"gain\": g}");
  jf::require_keys_within(value, path, {"target", "gain"});
  StrikeLearningParams params;
  params.target_W = jf::number_array(jf::member(value, path, "target"), jf::join(path, "target"), 3);
  params.gain = non_negative_or(value, path, "gain", params.gain);
  return params;
}

// One reader per controller: its keys (beside "type", "target", "kp" and "kd") and its parameters. A missing overload
// fails to compile (see read_params below).
FreeReleaseParams read_params(std::type_identity<FreeReleaseParams>, const json& c, const std::string& path, int,
                              ControllerSpec&) {
  jf::require_keys_within(c, path, {"type", "d", "motor_hold", "kp", "kd", "target"});
  return {number_or(c, path, "d", 0.0), motor_hold_or(c, path, MotorHoldKind::locked)};
}

LinkDampingRegulationParams read_params(std::type_identity<LinkDampingRegulationParams>, const json& c,
                                        const std::string& path, int, ControllerSpec&) {
  jf::require_keys_within(c, path, {"type", "K_E", "motor_hold", "kp", "kd", "target"});
  return {positive_or(c, path, "K_E", LinkDampingRegulationParams{}.gain_K_E_Nms_rad),
          motor_hold_or(c, path, MotorHoldKind::locked)};
}

PdHoldParams read_params(std::type_identity<PdHoldParams>, const json& c, const std::string& path, int n,
                         ControllerSpec& spec) {
  jf::require_keys_within(c, path, {"type", "theta_d_deg", "kp", "kd", "target"});
  if (c.contains("theta_d_deg")) {
    const Eigen::VectorXd theta_d = kRadPerDeg * jf::number_array(c["theta_d_deg"], jf::join(path, "theta_d_deg"), n);
    spec.hold_theta_d_rad.assign(theta_d.data(), theta_d.data() + n);
  }
  return {};
}

EnergyPumpingParams read_params(std::type_identity<EnergyPumpingParams>, const json& c, const std::string& path, int,
                                ControllerSpec&) {
  jf::require_keys_within(c, path, {"type", "eps", "v_s", "strike", "kp", "kd", "target"});
  EnergyPumpingParams params;
  params.eps = optional_positive(c, path, "eps");
  params.velocity_scale_rad2_s = optional_positive(c, path, "v_s");
  if (c.contains("strike")) params.strike = strike_learning_params(c["strike"], jf::join(path, "strike"));
  return params;
}

EspTrackingParams read_params(std::type_identity<EspTrackingParams>, const json& c, const std::string& path, int,
                              ControllerSpec&) {
  jf::require_keys_within(c, path,
                          {"type", "D", "K_theta", "D_theta", "compensate_friction", "reference", "reference_step", "target"});
  EspTrackingParams params;
  params.gains = esp_gains(c, path);
  params.reference = esp_reference_or(c, path, params.reference);
  params.reference_step_s = positive_or(c, path, "reference_step", params.reference_step_s);
  if (c.contains("reference_step") && params.reference != EspReferenceKind::seamed)  // would be ignored
    throw InputError(path + ".reference_step", "is the seamed reference's sample step: give it with reference \"seamed\"");
  return params;
}

NonModalParams read_params(std::type_identity<NonModalParams>, const json& c, const std::string& path, int,
                           ControllerSpec&) {
  jf::require_keys_within(c, path, {"type", "kp", "kd", "target"});
  return {};
}

EspDampingRegulationParams read_params(std::type_identity<EspDampingRegulationParams>, const json& c,
                                       const std::string& path, int, ControllerSpec&) {
  jf::require_keys_within(c, path, {"type", "K_E", "K_theta", "D_theta", "compensate_friction", "target"});
  EspDampingRegulationParams params;
  params.gain_K_E_Nms_rad = positive_or(c, path, "K_E", params.gain_K_E_Nms_rad);
  params.gains = esp_gains(c, path);
  return params;
}

// "free, link_damping_regulation, ...": every ControllerParams alternative's type name.
template <std::size_t... I>
std::string known_controller_types(std::index_sequence<I...>) {
  std::string known;
  ((known += (I == 0 ? "" : ", ") + std::string(std::variant_alternative_t<I, ControllerParams>::kType)), ...);
  return known;
}

// The alternative whose kType is `type`, read by its read_params overload.
template <std::size_t I = 0>
ControllerParams read_params(const std::string& type, const json& c, const std::string& path, int n,
                             ControllerSpec& spec) {
  if constexpr (I == std::variant_size_v<ControllerParams>) {
    const auto all = std::make_index_sequence<std::variant_size_v<ControllerParams>>();
    throw InputError(jf::join(path, "type"),
                     "unknown controller " + quoted_given(type) + " (known: " + known_controller_types(all) + ")");
  } else {
    using Params = std::variant_alternative_t<I, ControllerParams>;
    if (type == Params::kType) return read_params(std::type_identity<Params>(), c, path, n, spec);
    return read_params<I + 1>(type, c, path, n, spec);
  }
}

ControllerSpec controller_spec(const json& c, const Robot& robot) {
  const std::string path = "controller";
  if (!c.is_object()) throw InputError(path, "must be a JSON object with a \"type\"");
  const std::string type = jf::text(jf::member(c, path, "type"), jf::join(path, "type"));
  const int n = robot.dof();
  ControllerSpec spec;
  spec.params = read_params(type, c, path, n, spec);
  if (c.contains("target")) spec.target = mode_target(c["target"], jf::join(path, "target"));
  // The motor PD of the hold and of controllers 3, 5 and 7 (ESP and the link-damping laws without a hold ignore it).
  spec.motor_kp_Nm_rad = joint_gains_or_empty(c, path, "kp", n);
  spec.motor_kd_Nms_rad = joint_gains_or_empty(c, path, "kd", n);
  return spec;
}

InitialState initial_state(const json& value) {
  const std::string path = "initial";
  InitialState initial;
  if (!value.is_object())
    throw InputError(path, "must be a JSON object: {\"at\": \"equilibrium\"} or {\"on_generator\": k, \"energy\": J}");
  if (value.contains("at")) {
    jf::require_keys_within(value, path, {"at"});
    const std::string at = jf::text(value["at"], "initial.at");
    if (at != "equilibrium") throw InputError("initial.at", "must be \"equilibrium\", not \"" + at + "\"");
    return initial;
  }
  jf::require_keys_within(value, path, {"on_generator", "energy"});
  initial.kind = InitialState::Kind::on_generator;
  initial.mode = {mode_number(jf::member(value, path, "on_generator"), "initial.on_generator"),
                  jf::positive_number(jf::member(value, path, "energy"), "initial.energy")};
  return initial;
}

StartupParams startup_params(const json& value) {
  const std::string path = "startup";
  jf::require_keys_within(value, path,
                          {"target", "ramp_time", "switch_time", "D", "K_theta", "D_theta", "compensate_friction"});
  StartupParams startup;
  if (value.contains("target")) startup.target = mode_target(value["target"], "startup.target");
  startup.ramp_time_s = positive_or(value, path, "ramp_time", startup.ramp_time_s);
  startup.switch_time_s = positive_or(value, path, "switch_time", std::max(startup.switch_time_s, startup.ramp_time_s));
  startup.gains = esp_gains(value, path);
  return startup;
}

FrictionOverride friction(const json& value, const Robot& robot) {
  const std::string path = "friction";
  if (value.is_string()) {
    const std::string level = value.get<std::string>();
    if (level != "baseline" && level != "doubled")
      throw InputError(path, "must be \"baseline\", \"doubled\" or {\"motor\": ..., \"link\": ...}, not \"" + level + "\"");
    const double scale = level == "doubled" ? 2.0 : 1.0;
    return {scale * robot.motor_friction_Nms_rad, scale * robot.link_friction_Nms_rad};
  }
  jf::require_keys_within(value, path, {"motor", "link"});
  FrictionOverride out{robot.motor_friction_Nms_rad, robot.link_friction_Nms_rad};
  const int n = robot.dof();
  if (value.contains("motor")) out.motor_Nms_rad = jf::scalar_or_array(value["motor"], "friction.motor", n);
  if (value.contains("link")) out.link_Nms_rad = jf::scalar_or_array(value["link"], "friction.link", n);
  if ((out.motor_Nms_rad.array() < 0.0).any()) throw InputError("friction.motor", "must not be negative");
  if ((out.link_Nms_rad.array() < 0.0).any()) throw InputError("friction.link", "must not be negative");
  return out;
}

Eigen::Vector3d vector3(const json& value, const std::string& path) {
  return jf::number_array(value, path, 3);
}

// The plate: "z" (horizontal) or "point" with "normal"; the law "linear" (K, d) or "hunt_crossley" (K, lambda, n).
ImpactParams impacts(const json& value) {
  const std::string path = "impacts";
  jf::require_keys_within(value, path, {"z", "point", "normal", "law", "K", "d", "lambda", "n"});
  ImpactParams plate;
  if (value.contains("point") || value.contains("normal")) {
    if (value.contains("z")) throw InputError("impacts.z", "give either z or point and normal, not both");
    plate.oriented = true;
    plate.plane = PlatePlane{vector3(jf::member(value, path, "point"), "impacts.point"),
                             vector3(jf::member(value, path, "normal"), "impacts.normal")};
  }
  // No default height (one the user never set may hold the palm inside the plate): NaN until a sweep sets it.
  plate.plate_height_m = number_or(value, path, "z", kPlateHeightNotGiven);
  const std::string law = value.contains("law") ? jf::text(value["law"], "impacts.law") : "linear";
  if (law == "linear") {
    if (value.contains("lambda") || value.contains("n"))
      throw InputError(value.contains("n") ? "impacts.n" : "impacts.lambda", "belongs to the law \"hunt_crossley\"");
    plate.stiffness_N_m = positive_or(value, path, "K", plate.stiffness_N_m);
    plate.damping_Ns_m = non_negative_or(value, path, "d", plate.damping_Ns_m);
  } else if (law == "hunt_crossley") {
    if (value.contains("d")) throw InputError("impacts.d", "belongs to the law \"linear\": Hunt-Crossley damps by lambda");
    plate.law = ContactLaw::hunt_crossley;
    HuntCrossleyParams& hc = plate.hunt_crossley;
    hc.stiffness_N_mn = positive_or(value, path, "K", hc.stiffness_N_mn);
    hc.damping_Ns_mn1 = non_negative_or(value, path, "lambda", hc.damping_Ns_mn1);
    hc.exponent = positive_or(value, path, "n", hc.exponent);
  } else {
    throw InputError("impacts.law", "must be \"linear\" or \"hunt_crossley\", not \"" + law + "\"");
  }
  return plate;
}

json impacts_json(const ImpactParams& plate) {
  const PlatePlane plane = plate_plane(plate);
  json out = {{"point", vector_json(plane.point_W)}, {"normal", vector_json(plane.normal_W)}};
  switch (plate.law) {
    case ContactLaw::linear:
      out["law"] = "linear";
      out["K"] = plate.stiffness_N_m;
      out["d"] = plate.damping_Ns_m;
      break;
    case ContactLaw::hunt_crossley:
      out["law"] = "hunt_crossley";
      out["K"] = plate.hunt_crossley.stiffness_N_mn;
      out["lambda"] = plate.hunt_crossley.damping_Ns_mn1;
      out["n"] = plate.hunt_crossley.exponent;
      break;
  }
  return out;
}

// torque_limit_Nm: one positive number for every joint, one per joint, or {joint name: number} over the model's
// motor_torque_limit (infinite where it gives none).
Eigen::VectorXd torque_limits(const json& value, const Robot& robot) {
  const std::string path = "torque_limit_Nm";
  const int n = robot.dof();
  Eigen::VectorXd limits = robot.motor_torque_limit_Nm.size() == n
                               ? robot.motor_torque_limit_Nm
                               : Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  if (!value.is_object()) {
    limits = jf::scalar_or_array(value, path, n);
  } else {
    for (const auto& [joint, limit] : value.items()) {
      const int index = robot.rigid.body_index_of_joint(joint);
      if (index < 0) throw InputError(jf::join(path, joint), "is not an elastic joint of the model");
      limits(index) = jf::number(limit, jf::join(path, joint));
    }
  }
  if (!(limits.array() > 0.0).all()) throw InputError(path, "must be positive");
  return limits;
}

json number_or_null(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }
json vector_or_nulls(const Eigen::VectorXd& v) {
  json out = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(number_or_null(v(i)));
  return out;
}

json mode_target_json(const std::optional<ModeTarget>& target) {
  if (!target) return nullptr;
  return {{"generator", target->generator}, {"energy", target->energy_J}};
}

json esp_gains_json(const EspGains& g) {
  return {{"D", g.link_damping_Nms_rad}, {"K_theta", g.motor_stiffness_Nm_rad}, {"D_theta", g.motor_damping_Nms_rad},
          {"compensate_friction", g.compensate_friction}};
}

const char* hold_name(MotorHoldKind kind) {
  switch (kind) {
    case MotorHoldKind::locked: return "locked";
    case MotorHoldKind::pd: return "pd";
  }
  return "unknown";
}

// One writer per controller, the keys of its reader: every parameter is part of the canonical request (the cache key).
json params_json(const FreeReleaseParams& p) {
  return {{"d", p.link_damping_Nms_rad}, {"motor_hold", hold_name(p.motor_hold)}};
}
json params_json(const LinkDampingRegulationParams& p) {
  return {{"K_E", p.gain_K_E_Nms_rad}, {"motor_hold", hold_name(p.motor_hold)}};
}
json params_json(const PdHoldParams&) { return json::object(); }  // theta_d is the spec's theta_d_rad
json params_json(const EnergyPumpingParams& p) {
  json out = {{"eps", value_or_null(p.eps)}, {"v_s", value_or_null(p.velocity_scale_rad2_s)}, {"strike", nullptr}};
  if (p.strike)
    out["strike"] = {{"target", std::vector<double>(p.strike->target_W.data(), p.strike->target_W.data() + 3)},
                     {"gain", p.strike->gain}};
  return out;
}
json params_json(const EspTrackingParams& p) {
  json out = esp_gains_json(p.gains);
  out["reference"] = esp_reference_name(p.reference);
  if (p.reference == EspReferenceKind::seamed) out["reference_step"] = p.reference_step_s;  // the Fourier one has none
  return out;
}
json params_json(const NonModalParams&) { return json::object(); }
json params_json(const EspDampingRegulationParams& p) {
  json out = esp_gains_json(p.gains);
  out.erase("D");  // set online
  out["K_E"] = p.gain_K_E_Nms_rad;
  return out;
}

json controller_json(const ControllerSpec& spec) {
  json c = std::visit([](const auto& params) { return params_json(params); }, spec.params);
  c["type"] = controller_type_name(spec.params);
  c["target"] = mode_target_json(spec.target);
  c["kp"] = spec.motor_kp_Nm_rad;
  c["kd"] = spec.motor_kd_Nms_rad;
  c["theta_d_rad"] = spec.hold_theta_d_rad;
  return c;
}

// Frames as columns: a vector per scalar signal, an array of rows per vector signal.
json frame_columns(const std::vector<SimulationFrame>& frames) {
  json t = json::array(), E = json::array(), E_d = json::array(), supplied = json::array(), d = json::array(),
       F_z = json::array(), q = json::array(), qd = json::array(), theta = json::array(), thetad = json::array(),
       u = json::array(), tcp = json::array();
  for (const SimulationFrame& f : frames) {
    t.push_back(f.t_s);
    E.push_back(f.energy_J);
    E_d.push_back(number_or_null(f.energy_target_J));
    supplied.push_back(f.supplied_energy_J);
    d.push_back(f.link_damping_Nms_rad);
    F_z.push_back(f.contact_force_N);
    q.push_back(vector_json(f.q_rad));
    qd.push_back(vector_json(f.qd_rad_s));
    theta.push_back(vector_json(f.theta_rad));
    thetad.push_back(vector_json(f.thetad_rad_s));
    u.push_back(vector_json(f.u_Nm));
    tcp.push_back(vector_json(f.p_WTcp_W));
  }
  return {{"t", t}, {"E", E}, {"E_d", E_d}, {"supplied", supplied}, {"d", d}, {"F_z", F_z}, {"q", q}, {"qd", qd},
          {"theta", theta}, {"thetad", thetad}, {"u", u}, {"tcp", tcp}};
}

// The hits of a strike-learning run, each with its miss, and over the second half of them the mean miss distance and
// the hits' variance along the plate's two axes (the study's Var(x, y)); null without strike learning.
json strike_json(const std::vector<StrikeCycle>& cycles) {
  if (cycles.empty()) return nullptr;
  json hits = json::array();
  for (const StrikeCycle& c : cycles)
    hits.push_back({{"t", c.t_s}, {"tcp", vector_json(c.p_hit_W)}, {"miss", vector_json(c.miss_m)},
                    {"miss_distance", c.miss_m.norm()}});
  const std::size_t first = cycles.size() / 2;
  const double count = static_cast<double>(cycles.size() - first);
  Eigen::Vector2d mean = Eigen::Vector2d::Zero(), square = Eigen::Vector2d::Zero();
  double miss = 0.0;
  for (std::size_t k = first; k < cycles.size(); ++k) {
    mean += cycles[k].miss_m / count;
    miss += cycles[k].miss_m.norm() / count;
  }
  for (std::size_t k = first; k < cycles.size(); ++k) square += (cycles[k].miss_m - mean).cwiseAbs2() / count;
  return {{"hits", hits}, {"mean_miss_distance", miss}, {"hit_variance", vector_json(square)},
          {"last_half_from", first}};
}

const char* palm_mark_name(PalmMark::Kind kind) {
  switch (kind) {
    case PalmMark::Kind::rest_plus: return "rest_plus";
    case PalmMark::Kind::rest_minus: return "rest_minus";
    case PalmMark::Kind::plate_crossing: return "plate_crossing";
  }
  return "unknown";
}

}  // namespace

SimulationRequest simulation_request_from_json(const json& scenario, const Robot& robot) {
  if (!scenario.is_object()) throw InputError("scenario", "must be a JSON object");
  jf::require_keys_within(scenario, "",
                          {"model", "sigma_deg", "q_eq_deg", "theta_deg", "preset", "initial", "controller", "startup",
                           "friction", "impacts", "torque_limit_Nm", "duration", "sample_rate", "metrics", "integrator"});
  SimulationRequest request;
  request.setup = setup_request_from_json(scenario, robot);
  if (scenario.contains("initial")) request.initial = initial_state(scenario["initial"]);
  request.controller = controller_spec(jf::member(scenario, "", "controller"), robot);
  if (scenario.contains("startup")) request.startup = startup_params(scenario["startup"]);
  request.friction = scenario.contains("friction") ? friction(scenario["friction"], robot)
                                                   : FrictionOverride{robot.motor_friction_Nms_rad, robot.link_friction_Nms_rad};
  if (scenario.contains("impacts")) request.impacts = impacts(scenario["impacts"]);
  request.torque_limit_Nm = scenario.contains("torque_limit_Nm") ? torque_limits(scenario["torque_limit_Nm"], robot)
                                                                : robot.motor_torque_limit_Nm;
  request.duration_s = positive_or(scenario, "", "duration", request.duration_s);
  request.sample_rate_Hz = positive_or(scenario, "", "sample_rate", request.sample_rate_Hz);
  if (scenario.contains("metrics")) {
    const json& m = scenario["metrics"];
    jf::require_keys_within(m, "metrics", {"settle_time", "power_window"});
    request.metric_windows.settle_time_s = non_negative_or(m, "metrics", "settle_time", request.metric_windows.settle_time_s);
    if (m.contains("power_window")) {
      const Eigen::VectorXd window = jf::number_array(m["power_window"], "metrics.power_window", 2);
      if (!(window(0) >= 0.0 && window(1) > window(0)))
        throw InputError("metrics.power_window", "must be [t0, t1] with 0 <= t0 < t1");
      request.metric_windows.power_start_s = window(0);
      request.metric_windows.power_end_s = window(1);
    }
  }
  if (scenario.contains("integrator")) {
    const json& i = scenario["integrator"];
    jf::require_keys_within(i, "integrator", {"rtol", "atol", "max_step"});
    request.integrator.relative_tolerance = positive_or(i, "integrator", "rtol", request.integrator.relative_tolerance);
    request.integrator.absolute_tolerance = positive_or(i, "integrator", "atol", request.integrator.absolute_tolerance);
    request.integrator.max_step_s = positive_or(i, "integrator", "max_step", request.integrator.max_step_s);
  }
  return request;
}

json canonical_simulation_json(const SimulationRequest& r, const std::string& model_id) {
  json c = setup_json(r.setup, AngleUnit::rad);
  c["model"] = model_id;
  c["initial"] = r.initial.kind == InitialState::Kind::equilibrium
                     ? json{{"at", "equilibrium"}}
                     : json{{"on_generator", r.initial.mode.generator}, {"energy", r.initial.mode.energy_J}};
  c["controller"] = controller_json(r.controller);
  if (r.startup) {
    const StartupParams& s = *r.startup;
    c["startup"] = {{"target", s.target ? mode_target_json(s.target) : json(nullptr)}, {"ramp_time", s.ramp_time_s},
                    {"switch_time", s.switch_time_s}, {"gains", esp_gains_json(s.gains)}};
  } else {
    c["startup"] = nullptr;
  }
  c["friction"] = {{"motor", vector_json(r.friction.motor_Nms_rad)}, {"link", vector_json(r.friction.link_Nms_rad)}};
  c["impacts"] = r.impacts ? impacts_json(*r.impacts) : json(nullptr);
  c["torque_limit_Nm"] = vector_or_nulls(r.torque_limit_Nm);  // null: unlimited
  c["duration"] = r.duration_s;
  c["sample_rate"] = r.sample_rate_Hz;
  c["metrics"] = {{"settle_time", r.metric_windows.settle_time_s},
                  {"power_window", {r.metric_windows.power_start_s, r.metric_windows.power_end_s}}};
  // Results of CVODE (before issue 10's own BDF, which also interpolates the frames' signals) keep their own keys.
  c["integrator"] = {{"rtol", r.integrator.relative_tolerance}, {"atol", r.integrator.absolute_tolerance},
                     {"max_step", r.integrator.max_step_s}, {"method", "bdf"}};
  return c;
}

json simulation_metrics_to_json(const SimulationMetrics& m) {
  return {{"settle_time", m.settle_time_s},
          {"energy_error_ss", number_or_null(m.energy_error_ss_rms_J)},
          {"energy_error_mean", number_or_null(m.energy_error_ss_mean_J)},
          {"energy_error_band", {number_or_null(m.energy_error_ss_min_J), number_or_null(m.energy_error_ss_max_J)}},
          {"distance_to_mode", number_or_null(m.distance_to_mode_rad)},
          {"palm_var_xy", {number_or_null(m.palm_var_xy_m2.x()), number_or_null(m.palm_var_xy_m2.y())}},
          {"palm_samples", m.palm_samples},
          {"mechanical_power", number_or_null(m.mechanical_power_W)},
          {"energy_balance_error", m.energy_balance_error_J},
          {"final_energy", m.final_energy_J},
          {"saturated_time", vector_json(m.saturated_time_s)},
          {"saturation_count", std::vector<int>(m.saturation_count.data(),
                                                m.saturation_count.data() + m.saturation_count.size())}};
}

json simulation_result_to_json(const SimulationResult& result, const Robot& robot) {
  json out;
  out["joints"] = json::array();
  for (const Body& body : robot.rigid.bodies) out["joints"].push_back(body.joint_name);
  const SimulationSetup& s = result.setup;
  out["setup"] = {{"q_eq_rad", vector_json(s.q_eq_rad)}, {"theta_0_rad", vector_json(s.theta_0_rad)}};
  out["setup"]["mode"] = s.q_plus_rad.size() == 0
                             ? json(nullptr)
                             : json{{"generator", s.target.generator}, {"energy", s.target.energy_J},
                                    {"is_target", s.has_target}, {"period_s", s.target_period_s},
                                    {"q_plus_rad", vector_json(s.q_plus_rad)}, {"q_minus_rad", vector_json(s.q_minus_rad)}};
  out["frames"] = frame_columns(result.frames);
  out["events"] = json::array();
  for (const SimulationEvent& e : result.events)
    out["events"].push_back({{"t", e.t_s}, {"kind", event_kind_name(e.kind)},
                             {"joint", e.joint >= 0 ? json(robot.rigid.bodies[e.joint].joint_name) : json(nullptr)},
                             {"message", e.message}});
  out["palm_marks"] = json::array();
  for (const PalmMark& mark : result.palm_marks)
    out["palm_marks"].push_back({{"t", mark.t_s}, {"kind", palm_mark_name(mark.kind)},
                                 {"tcp", vector_json(mark.p_WTcp_W)}, {"q", vector_json(mark.q_rad)}});
  out["metrics"] = simulation_metrics_to_json(result.metrics);
  out["strike"] = strike_json(result.strike_cycles);
  out["stop"] = {{"reason", stop_reason_name(result.stop_reason)}, {"message", result.stop_message},
                 {"end_time", result.end_time_s}};
  out["timing"] = {{"seconds", result.wall_time_s}, {"integration_seconds", result.integration_time_s},
                   {"realtime_factor", result.realtime_factor}};
  out["solver"] = {{"steps", result.solver.steps}, {"rhs_evaluations", result.solver.rhs_evaluations},
                   {"jacobian_evaluations", result.solver.jacobian_evaluations},
                   {"root_events", result.solver.root_events}};
  out["warnings"] = simulation_warnings_json(robot);
  for (const json& warning : warnings_json(result.warnings)) out["warnings"].push_back(warning);
  return out;
}

PlateSweepRequest plate_sweep_request_from_json(const json& body, const Robot& robot) {
  constexpr std::size_t kMaxHeights = 200;
  PlateSweepRequest request;
  std::vector<PlateHeightOrigin> given;
  for (PlateHeightOrigin origin :
       {PlateHeightOrigin::base_frame, PlateHeightOrigin::lowest_palm_point, PlateHeightOrigin::across_swing})
    if (body.is_object() && body.contains(plate_heights_field(origin))) given.push_back(origin);
  if (given.size() > 1)
    throw InputError(plate_heights_field(given.back()),
                     "give one of heights (base frame), heights_above_lowest or heights_across_swing");
  request.origin = given.empty() ? PlateHeightOrigin::base_frame : given.front();
  const std::string field = plate_heights_field(request.origin);
  json scenario = body;
  const json heights = jf::member(body, "", field);
  scenario.erase(field);
  if (request.origin == PlateHeightOrigin::across_swing) {
    request.swing_height_count = jf::integer(heights, field);
    if (request.swing_height_count < 1 || request.swing_height_count > static_cast<int>(kMaxHeights))
      throw InputError(field, "must be a count of 1 .. " + std::to_string(kMaxHeights) + " plate heights");
    request.scenario = simulation_request_from_json(scenario, robot);
    return request;
  }
  if (!heights.is_array() || heights.empty() || heights.size() > kMaxHeights)
    throw InputError(field, "must be an array of 1 .. " + std::to_string(kMaxHeights) + " plate heights [m]");
  request.plate_heights_m = std::vector<double>(heights.size());
  for (std::size_t k = 0; k < heights.size(); ++k)
    request.plate_heights_m[k] = jf::number(heights[k], field + "[" + std::to_string(k) + "]");
  request.scenario = simulation_request_from_json(scenario, robot);
  return request;
}

json canonical_plate_sweep_json(const PlateSweepRequest& request, const std::string& model_id) {
  json canonical = canonical_simulation_json(request.scenario, model_id);
  const char* field = plate_heights_field(request.origin);
  if (request.origin == PlateHeightOrigin::across_swing)
    canonical[field] = request.swing_height_count;
  else
    canonical[field] = request.plate_heights_m;
  return canonical;
}

std::string plate_sweep_csv(const json& result) {
  std::ostringstream out;
  out << std::setprecision(10);
  const char* columns[] = {"plate_z", "above_lowest", "hits", "energy_lost_per_hit", "peak_force", "distance_to_mode",
                           "final_energy", "keeps_mode", "stop_reason"};
  for (std::size_t c = 0; c < std::size(columns); ++c) out << (c ? "," : "") << columns[c];
  out << "\n";
  for (const json& point : result.at("points")) {
    for (std::size_t c = 0; c < std::size(columns); ++c) {
      const json& value = point.at(columns[c]);
      out << (c ? "," : "");
      if (value.is_string()) out << value.get<std::string>();
      else if (!value.is_null()) out << value.dump();
    }
    out << "\n";
  }
  return out.str();
}

json plate_sweep_to_json(const PlateSweepResult& result) {
  json points = json::array();
  for (const PlateSweepPoint& p : result.points)
    points.push_back({{"plate_z", p.plate_height_m}, {"above_lowest", number_or_null(p.above_lowest_m)},
                      {"hits", p.hits}, {"energy_lost_per_hit", number_or_null(p.energy_lost_per_hit_J)},
                      {"peak_force", p.peak_force_N}, {"distance_to_mode", number_or_null(p.distance_to_mode_rad)},
                      {"final_energy", p.final_energy_J}, {"keeps_mode", p.keeps_mode},
                      {"stop_reason", stop_reason_name(p.stop_reason)}});
  const SimulationSetup& s = result.setup;
  return {{"setup", {{"q_eq_rad", vector_json(s.q_eq_rad)}, {"theta_0_rad", vector_json(s.theta_0_rad)},
                     {"mode", {{"generator", s.target.generator}, {"energy", s.target.energy_J},
                               {"period_s", s.target_period_s}}}}},
          {"lowest_palm_z", number_or_null(result.lowest_palm_z_m)},
          {"keeps_mode_distance", kKeepsModeDistance_rad},
          {"cancelled", result.cancelled},
          {"points", points}};
}

json simulation_warnings_json(const Robot& robot) {
  std::vector<InputWarning> warnings = robot.warnings;
  warnings.insert(warnings.end(), robot.simulation_defaults.begin(), robot.simulation_defaults.end());
  return warnings_json(warnings);
}

std::string simulation_csv(const json& result) {
  const json& joints = result.at("joints");
  const json& f = result.at("frames");
  std::ostringstream out;
  out << std::setprecision(10);
  out << "t";
  for (const char* signal : {"q", "qd", "theta", "thetad", "u"})
    for (const json& joint : joints) out << "," << signal << "_" << joint.get<std::string>();
  out << ",E,E_d,supplied,d,tcp_x,tcp_y,tcp_z,F_z\n";
  const std::size_t count = f.at("t").size();
  const auto cell = [&](const json& value) {
    if (value.is_null()) out << ",";
    else out << "," << value.get<double>();
  };
  for (std::size_t k = 0; k < count; ++k) {
    out << f["t"][k].get<double>();
    for (const char* signal : {"q", "qd", "theta", "thetad", "u"})
      for (const json& value : f[signal][k]) cell(value);
    for (const char* signal : {"E", "E_d", "supplied", "d"}) cell(f[signal][k]);
    for (const json& value : f["tcp"][k]) cell(value);
    cell(f["F_z"][k]);
    out << "\n";
  }
  return out.str();
}

}  // namespace nnm::api
