#include "server/api/model_json.hpp"

#include <cmath>

#include "engine/common/angles.hpp"
#include "server/api/vector_json.hpp"

namespace nnm::api {
namespace {

const char* shape_name(Visual::Shape shape) {
  switch (shape) {
    case Visual::Shape::mesh: return "mesh";
    case Visual::Shape::box: return "box";
    case Visual::Shape::cylinder: return "cylinder";
    case Visual::Shape::sphere: return "sphere";
  }
  return "mesh";
}

nlohmann::json visual_json(const Visual& visual, const MeshUrl& mesh_url) {
  nlohmann::json out = {{"link", visual.link_name}, {"body", visual.body}, {"origin", pose_json(visual.X_BV)},
                        {"shape", shape_name(visual.shape)}, {"rgba", vector_json(visual.rgba)}};
  switch (visual.shape) {
    case Visual::Shape::mesh: {
      const std::optional<std::string> url = mesh_url(visual);
      out["mesh_url"] = url ? nlohmann::json(*url) : nlohmann::json(nullptr);
      out["scale"] = vector_json(visual.size);
      if (visual.mesh_missing())  // drawn instead of the mesh, so the link is never invisible
        out["placeholder"] = {{"shape", "box"}, {"size", vector_json(visual.placeholder_size_m)},
                              {"origin", pose_json(visual.X_BPlaceholder)}};
      break;
    }
    case Visual::Shape::box: out["size"] = vector_json(visual.size); break;
    case Visual::Shape::cylinder:
      out["radius"] = visual.size[0];
      out["length"] = visual.size[1];
      break;
    case Visual::Shape::sphere: out["radius"] = visual.size[0]; break;
  }
  return out;
}

}  // namespace

nlohmann::json pose_json(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.rotation());
  return {{"xyz", vector_json(X.translation())}, {"quat_xyzw", {q.x(), q.y(), q.z(), q.w()}}};
}

nlohmann::json warnings_json(const std::vector<InputWarning>& warnings) {
  nlohmann::json out = nlohmann::json::array();
  for (const InputWarning& warning : warnings) out.push_back({{"field", warning.field}, {"message", warning.message}});
  return out;
}

nlohmann::json model_json(const Robot& robot, const std::string& id, const MeshUrl& mesh_url,
                          const std::vector<InputWarning>& warnings) {
  const Model& model = robot.rigid;
  nlohmann::json joints = nlohmann::json::array(), bodies = nlohmann::json::array();
  for (int i = 0; i < robot.dof(); ++i) {
    const Body& body = model.bodies[i];
    const SigmaRange range = sigma_range(robot.elastic[i]);
    joints.push_back({{"name", body.joint_name},
                      {"lower", body.lower},
                      {"upper", body.upper},
                      {"sigma_range_deg", {kDegPerRad * range.lower_rad, kDegPerRad * range.upper_rad}},
                      {"elastic_type", elastic_type_name(robot.elastic[i])},
                      // the model file's motor_torque_limit, the Simulate tab's default; null: unlimited
                      {"torque_limit_Nm", i < robot.motor_torque_limit_Nm.size() && std::isfinite(robot.motor_torque_limit_Nm(i))
                                              ? nlohmann::json(robot.motor_torque_limit_Nm(i)) : nlohmann::json(nullptr)}});
    bodies.push_back({{"joint", body.joint_name},
                      {"link", body.link_name},
                      {"parent", body.parent},
                      {"kind", body.kind == JointKind::revolute ? "revolute" : "prismatic"},
                      {"origin", pose_json(body.X_PJ)},
                      {"axis", vector_json(body.axis_J)}});
  }
  nlohmann::json presets = nlohmann::json::array();
  for (const Preset& preset : robot.presets)
    presets.push_back({{"name", preset.name},
                       {"sigma_deg", vector_json(preset.sigma_rad, kDegPerRad)},
                       {"q_eq_deg", vector_json(preset.q_eq_rad, kDegPerRad)}});
  nlohmann::json frames = nlohmann::json::array();
  for (const Frame& frame : model.frames)
    frames.push_back({{"name", frame.name}, {"body", frame.body}, {"origin", pose_json(frame.X_BF)}});
  nlohmann::json visuals = nlohmann::json::array();
  for (const Visual& visual : model.visuals) visuals.push_back(visual_json(visual, mesh_url));
  const std::string tcp_name = robot.tcp_frame >= 0 ? model.frames[robot.tcp_frame].name : "";
  return {{"id", id},
          {"name", robot.name},
          {"dof", robot.dof()},
          {"joints", joints},
          {"sigma_default_deg", vector_json(robot.sigma_default_rad, kDegPerRad)},
          {"presets", presets},
          {"tcp", {{"name", tcp_name}, {"link", robot.tcp_link}, {"frame", robot.tcp_frame}}},
          {"bodies", bodies},
          {"frames", frames},
          {"visuals", visuals},
          {"gravity", vector_json(model.gravity_W)},
          {"warnings", warnings_json(warnings)}};
}

}  // namespace nnm::api
