#include "server/cli/design_command.hpp"

#include <fstream>
#include <iomanip>
#include <iostream>
#include <cstdint>
#include <functional>
#include <optional>
#include <sstream>
#include <string>

#include "engine/common/errors.hpp"
#include "engine/design/design.hpp"
#include "engine/model/json_fields.hpp"
#include "engine/model/text_file.hpp"
#include "server/api/design_json.hpp"
#include "server/cli/options.hpp"
#include "server/cluster/mpi_design.hpp"

namespace nnm::cli {
namespace {

const CommandSpec kDesign{
    "design",
    "Searches the stiffness presets and equilibria of a spec file for the mode its target asks for (frequency, palm "
    "stroke direction, stroke, stability at an energy): a Sobol sample screened by the linear modes, the promising "
    "setups continued to the target energy as `nnm modes` does, the best polished with NLopt (BOBYQA). Writes the "
    "result JSON (candidates best first, every evaluated sample, timing), a progress line on stderr and the best "
    "candidates as JSON on stdout. Under mpirun / srun the setups are spread over the processes (each using the "
    "spec's threads) and rank 0 writes the result.",
    {{"model", "FILE", "model file (JSON next to its URDF)", true},
     {"spec", "FILE", "design spec JSON (README, \"Mode design\")", true},
     {"out", "FILE", "result JSON", true}}};

void print_progress(const DesignProgress& p) {
  std::ostringstream line;
  line << "\rsetup " << p.evaluated << "/" << p.budget;
  if (p.sample->mode) line << ": generator " << p.sample->mode->generator << " " << std::setprecision(4)
                           << p.sample->mode->frequency_hz << " Hz, score " << p.sample->mode->score;
  line << "          ";
  std::cerr << line.str() << std::flush;
}

struct DesignInputs {
  Robot robot;
  DesignSpec spec;
  nlohmann::json body;            // the spec file as read: the result keeps it
  std::uint64_t fingerprint = 0;  // of the spec and the model's files: the same on every rank of one design
};

DesignInputs read_inputs(const Options& options) {
  Robot robot = load_robot(options.value("model"));
  const std::string spec_path = options.value("spec");
  const std::string spec_text = read_text_file(spec_path, "--spec", kMaxScenarioFileBytes);
  const nlohmann::json body = json_fields::parse_document(spec_text, "--spec", "'" + spec_path + "'");
  DesignSpec spec;
  try {
    spec = api::design_spec_from_json(body, robot);
  } catch (const InputError& e) {
    throw InputError(spec_path + ": " + e.field(), e.reason());
  }
  const std::string files =
      body.dump() + read_text_file(robot.model_path, "--model", kMaxModelFileBytes) +
      read_text_file(robot.urdf_path, "--model", kMaxUrdfFileBytes);
  return {std::move(robot), std::move(spec), body, std::hash<std::string>{}(files)};
}

std::ofstream open_out(const Options& options) {
  std::ofstream out(options.value("out"));
  if (!out) throw InputError("--out", "cannot write '" + options.value("out") + "'");
  return out;
}

// Runs the design (on the executor, when given), writes the result and prints the best candidates; 1 when there is
// no candidate.
int design_and_write(const DesignInputs& inputs, const DesignExecutor& executor, std::ofstream& out) {
  DesignCallbacks callbacks;
  callbacks.on_progress = print_progress;
  callbacks.executor = executor;
  const DesignResult result = run_design(inputs.robot, inputs.spec, callbacks);
  nlohmann::json json = api::design_result_to_json(result, inputs.robot);
  json["spec"] = inputs.body;
  out << json.dump() << "\n";
  std::cerr << "\r" << result.evaluations << " continuations in " << std::setprecision(3) << result.seconds << " s"
            << std::string(40, ' ') << "\n";
  if (!result.failure.empty()) {
    std::cerr << "nnm design: no candidate: " << result.failure << "\n";
    return 1;
  }
  nlohmann::json best = nlohmann::json::array();
  for (std::size_t i = 0; i < std::min<std::size_t>(3, json["candidates"].size()); ++i) best.push_back(json["candidates"][i]);
  std::cout << best.dump(2) << "\n";
  return 0;
}

// Under a launcher every rank reads the inputs itself; the lowest rank that cannot says why (one line) and every rank
// exits before any waits for another. Rank 0 then runs the design, the others serve it, and each reports its share.
int design_under_mpi(cluster::MpiDesign& mpi, const Options& options) {
  std::optional<DesignInputs> inputs;
  std::ofstream out;
  std::string failure;
  try {
    inputs.emplace(read_inputs(options));
    if (mpi.is_root()) out = open_out(options);
  } catch (const std::exception& e) {
    failure = e.what();
  }
  if (!mpi.same_as_root(inputs ? inputs->fingerprint : 0) && failure.empty())
    failure = "its spec or model files differ from rank 0's (every rank must read the same files)";
  if (const int failed = mpi.first_failed(failure.empty()); failed >= 0) {
    if (failed == mpi.rank())
      std::cerr << "nnm design: error: " << (mpi.is_root() ? "" : "rank " + std::to_string(failed) + ": ") << failure << "\n";
    return 2;
  }
  try {
    if (!mpi.is_root()) {
      mpi.serve(inputs->robot, inputs->spec);
      mpi.report_share();
      return 0;
    }
    if (mpi.processes() == 1) return design_and_write(*inputs, {}, out);
    const int status = design_and_write(*inputs, mpi.executor(inputs->robot, inputs->spec), out);
    mpi.report_share();
    return status;
  } catch (const std::exception& e) {
    mpi.abort_all(e.what());
  }
}

}  // namespace

int run_design_command(const std::vector<std::string>& args) {
  std::string help;
  const std::optional<Options> options = parse_options(kDesign, args, help);
  if (!options) {
    std::cout << help;
    return 0;
  }
  // Before anything else: MPI_Init under a launcher, so that every rank reads the same inputs the same way.
  if (const std::unique_ptr<cluster::MpiDesign> mpi = cluster::MpiDesign::join_if_launched())
    return design_under_mpi(*mpi, *options);
  const DesignInputs inputs = read_inputs(*options);
  std::ofstream out = open_out(*options);
  return design_and_write(inputs, {}, out);
}

}  // namespace nnm::cli
