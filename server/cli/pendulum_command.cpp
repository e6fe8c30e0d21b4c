#include "server/cli/pendulum_command.hpp"

#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "engine/common/errors.hpp"
#include "engine/model/pendulum_inertia.hpp"
#include "server/cli/options.hpp"

namespace nnm::cli {
namespace {

const CommandSpec kPendulum{
    "pendulum-inertia",
    "Moment of inertia of a tool from its swing as a physical pendulum (study eqs. 2.8-2.9): "
    "J_o = m g d T^2 / (4 pi^2) about the pivot, J_cm = J_o - m d^2 about the parallel axis through the COM. "
    "Prints JSON {\"J_o\", \"J_cm\"} in kg m^2.",
    {{"mass", "KG", "mass of the swinging body [kg], 1e-6 .. 1e4", true},
     {"distance", "M", "pivot axis to centre of mass [m], 1e-4 .. 100 (the study's d = d1 + 0.268 m)", true},
     {"period", "S", "measured full period of small swings [s], 1e-3 .. 1e4", true},
     {"gravity", "M_S2", "gravitational acceleration [m/s^2], 0.01 .. 1000 (default 9.81, the study's)"}}};

}  // namespace

int run_pendulum_command(const std::vector<std::string>& args) {
  std::string help;
  const std::optional<Options> options = parse_options(kPendulum, args, help);
  if (!options) {
    std::cout << help;
    return 0;
  }
  PendulumMeasurement measurement;
  measurement.mass_kg = options->number("mass");
  measurement.d_m = options->number("distance");
  measurement.period_s = options->number("period");
  if (options->has("gravity")) measurement.gravity_m_s2 = options->number("gravity");
  PendulumInertia inertia;
  try {
    inertia = pendulum_inertia(measurement);
  } catch (const InputError& e) {
    // The engine names its struct members; the user typed options.
    const std::map<std::string, std::string> option_of{
        {"mass_kg", "--mass"}, {"d_m", "--distance"}, {"period_s", "--period"}, {"gravity_m_s2", "--gravity"}};
    const auto found = option_of.find(e.field());
    throw InputError(found == option_of.end() ? e.field() : found->second, e.reason());
  }
  std::cout << nlohmann::json{{"J_o", inertia.J_o_kg_m2}, {"J_cm", inertia.J_cm_kg_m2}}.dump(2) << "\n";
  return 0;
}

}  // namespace nnm::cli
