#include "server/cli/inspect_command.hpp"

#include <cmath>
#include <iostream>

#include "engine/common/angles.hpp"
#include "engine/common/errors.hpp"
#include "engine/inspect/robot_summary.hpp"
#include "server/api/inspect_json.hpp"
#include "server/cli/options.hpp"
#include "server/cli/warnings_output.hpp"

namespace nnm::cli {
namespace {

const CommandSpec kInspect{
    "inspect",
    "Prints one JSON object: joints with limits, link masses (after merging fixed links), M(q), g(q), h = C(q,q')q' + "
    "g(q), the TCP pose, the gravity potential V_g(q) and each elastic element. Radians and SI in the output.",
    {{"model", "FILE", "model file (JSON next to its URDF)", true},
     {"q-deg", "a,b,..", "link configuration [deg] (default: all zero)"},
     {"q", "a,b,..", "link configuration [rad]"},
     {"qd", "a,b,..", "link velocities [rad/s] (default: zero)"},
     {"sigma-deg", "s|s1,s2,..", "stiffness preset [deg], one for all joints or one per joint (default: the model's)"}}};

// n values from a list option: one value is repeated for every joint only where `broadcast` is true.
Eigen::VectorXd joint_vector(const Options& options, const std::string& name, int n, double scale, bool broadcast) {
  const std::vector<double> values = options.numbers(name);
  if (broadcast && values.size() == 1) return Eigen::VectorXd::Constant(n, values[0] * scale);
  if (static_cast<int>(values.size()) != n)
    throw InputError("--" + name, "needs " + std::to_string(n) + " comma-separated values, got " + std::to_string(values.size()));
  return scale * Eigen::Map<const Eigen::VectorXd>(values.data(), n);
}

// A summary with a non-finite number is refused naming what made it: M, g, the pose and V_g depend on q alone, h also
// on q' (whose square overflows first).
void check_finite(const RobotSummary& summary, const Options& options) {
  const std::string q_option = options.has("q") ? "--q" : "--q-deg";
  if (!(summary.M.allFinite() && summary.g.allFinite() && summary.p_WTcp.allFinite() && summary.R_WTcp.allFinite() &&
        std::isfinite(summary.gravity_potential_J)))
    throw InputError(q_option, "M(q), g(q) or the TCP pose is not finite at this configuration");
  if (!summary.h.allFinite())
    throw InputError("--qd", "h = C(q, q') q' + g(q) overflows at these velocities (not finite)");
}

}  // namespace

int run_inspect_command(const std::vector<std::string>& args) {
  std::string help;
  const std::optional<Options> options = parse_options(kInspect, args, help);
  if (!options) {
    std::cout << help;
    return 0;
  }
  if (options->has("q-deg") && options->has("q")) throw InputError("--q", "give --q or --q-deg, not both");
  const Robot robot = load_robot(options->value("model"));
  print_warnings("inspect", robot.warnings);
  const int n = robot.dof();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(n), qd = Eigen::VectorXd::Zero(n);
  if (options->has("q-deg")) q = joint_vector(*options, "q-deg", n, kRadPerDeg, false);
  if (options->has("q")) q = joint_vector(*options, "q", n, 1.0, false);
  if (options->has("qd")) qd = joint_vector(*options, "qd", n, 1.0, false);
  const Eigen::VectorXd sigma =
      options->has("sigma-deg") ? joint_vector(*options, "sigma-deg", n, kRadPerDeg, true) : robot.sigma_default_rad;
  const RobotSummary summary = summarize_robot(robot, q, qd, sigma);
  check_finite(summary, *options);
  std::cout << api::robot_summary_to_json(robot, summary).dump(2) << "\n";
  return 0;
}

}  // namespace nnm::cli
