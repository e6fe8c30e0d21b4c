#include "server/api/inspect_json.hpp"

#include <cmath>

namespace nnm::api {
namespace {
// JSON has no infinity: an unbounded joint limit or deflection is null.
nlohmann::json finite_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }
}  // namespace

nlohmann::json matrix_to_json(const Eigen::MatrixXd& matrix) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index r = 0; r < matrix.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < matrix.cols(); ++c) row.push_back(matrix(r, c));
    rows.push_back(std::move(row));
  }
  return rows;
}

nlohmann::json robot_summary_to_json(const Robot& robot, const RobotSummary& summary) {
  nlohmann::json out;
  out["name"] = robot.name;
  out["joints"] = nlohmann::json::array();
  out["links"] = nlohmann::json::array();
  for (const Body& body : robot.rigid.bodies) {
    out["joints"].push_back({{"name", body.joint_name}, {"lower", finite_or_null(body.lower)}, {"upper", finite_or_null(body.upper)}});
    out["links"].push_back({{"name", body.link_name}, {"mass", body.inertia.mass_kg}});
  }
  out["mass_total"] = summary.total_mass_kg;
  out["M"] = matrix_to_json(summary.M);
  out["g"] = std::vector<double>(summary.g.data(), summary.g.data() + summary.g.size());
  out["h"] = std::vector<double>(summary.h.data(), summary.h.data() + summary.h.size());
  out["tcp"] = {{"name", robot.rigid.frames[robot.tcp_frame].name},
                {"p", {summary.p_WTcp.x(), summary.p_WTcp.y(), summary.p_WTcp.z()}},
                {"R", matrix_to_json(summary.R_WTcp)}};
  out["V"] = summary.gravity_potential_J;
  out["elastic"] = nlohmann::json::array();
  for (const ElasticSummary& e : summary.elastic)
    out["elastic"].push_back({{"joint", e.joint}, {"type", e.type}, {"sigma_deg", e.sigma_rad * 180.0 / M_PI},
                              {"k0", e.stiffness_at_zero_Nm_rad}, {"phi_max", finite_or_null(e.deflection_bound_rad)}});
  return out;
}

}  // namespace nnm::api
