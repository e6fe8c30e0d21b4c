#include "server/app/import_command.hpp"

#include <filesystem>
#include <iostream>

#include "engine/common/errors.hpp"
#include "engine/model/json_fields.hpp"
#include "engine/model/text_file.hpp"
#include "server/app/job_kind.hpp"
#include "server/cli/options.hpp"
#include "server/store/content_hash.hpp"
#include "server/store/job_store.hpp"

namespace nnm::app {
namespace {

const cli::CommandSpec kSpec{
    "import",
    "Stores the result of `nnm design --out` computed elsewhere (a cluster: mpirun / srun) as a done design job of "
    "a `nnm serve` store: it then opens in the dashboard (Jobs, Design tab), GET /api/results/{id} serves it, and "
    "posting the same spec is a cache hit. Run it while that server is stopped. Prints the job id.",
    {{"data", "DIR", "the store of `nnm serve --data` (default ./nnmlab-data)"},
     {"models", "DIR", "the models of `nnm serve --models` (default <repo>/meshes)"},
     {"model", "ID", "the model id the design was computed for (its file name without .json)", true},
     {"spec", "FILE", "the design spec the result was computed from", true},
     {"result", "FILE", "the result JSON of `nnm design --out`", true}}};

// A design result holds every evaluated setup: 800 bytes each on the David-like arm (measured, 68 samples), more with
// more joints, so 1e5 samples (design_json's maximum) in well under this.
constexpr std::uintmax_t kMaxResultFileBytes = std::uintmax_t{512} << 20;

nlohmann::json read_json(const std::string& path, const std::string& option, std::uintmax_t max_bytes) {
  return json_fields::parse_document(read_text_file(path, option, max_bytes), option, "'" + path + "'");
}

const JobKind& design_kind() {
  static const JobKind kind = design_job_kind();
  return kind;
}

// A candidate as design_candidate_to_json writes it: its numbers, its generator and one angle per joint.
void check_candidate(const nlohmann::json& candidate, const std::string& path, int joints) {
  namespace jf = json_fields;
  if (!candidate.is_object()) throw InputError(path, "must be an object");
  const int generator = jf::integer(jf::member(candidate, path, "generator"), path + ".generator");
  if (generator < 1 || generator > joints)
    throw InputError(path + ".generator", "must be 1.." + std::to_string(joints) + " (a mode of the model)");
  for (const char* key : {"energy", "frequency_hz", "direction_error_deg", "stroke_m", "straightness", "score"})
    jf::number(jf::member(candidate, path, key), path + "." + key);
  jf::number_array(jf::member(candidate, path, "palm_direction"), path + ".palm_direction", 3);
  for (const char* key : {"sigma_deg", "q_eq_deg", "theta_deg"})
    jf::number_array(jf::member(candidate, path, key), path + "." + key, joints);
  if (!jf::member(candidate, path, "stable").is_boolean()) throw InputError(path + ".stable", "must be true or false");
  if (!jf::member(candidate, path, "terms").is_object()) throw InputError(path + ".terms", "must be an object");
}

// The result was computed for this model: a design result with one joint name per model joint, in order, whose
// candidates have the shapes design results have and whose found says whether there is one.
void check_result(const nlohmann::json& result, const ModelEntry& model) {
  for (const char* key : {"joints", "candidates", "samples", "timing", "found", "spec"})
    if (!result.is_object() || !result.contains(key))
      throw InputError("--result", std::string("is not a result of nnm design (no '") + key + "')");
  nlohmann::json joints = nlohmann::json::array();
  for (const Body& body : model.robot->rigid.bodies) joints.push_back(body.joint_name);
  if (result["joints"] != joints)
    throw InputError("--result", "its joints " + result["joints"].dump() + " are not model '" + model.id + "'s " + joints.dump());
  const nlohmann::json& candidates = result["candidates"];
  if (!candidates.is_array()) throw InputError("--result", "candidates: must be an array");
  if (!result["samples"].is_array()) throw InputError("--result", "samples: must be an array");
  if (!result["found"].is_boolean() || result["found"].get<bool>() == candidates.empty())
    throw InputError("--result", "found: must be true when there are candidates and false when there are none");
  try {
    for (std::size_t k = 0; k < candidates.size(); ++k)
      check_candidate(candidates[k], "candidates[" + std::to_string(k) + "]", static_cast<int>(joints.size()));
  } catch (const InputError& e) {
    throw InputError("--result", e.message());
  }
}

// The job of a spec body; its errors named "<option>: <field>".
jobs::JobSpec design_job(nlohmann::json body, const ModelEntry& model, const std::string& option) {
  if (body.is_object()) body.erase("model");
  try {
    return design_kind().prepare(body, model, RequestLimits{});
  } catch (const InputError& e) {
    throw InputError(option, e.message());
  }
}

// The store of `nnm serve --data`, created when missing; a path that cannot be one is --data's error.
store::JobStore open_store(const std::string& data) {
  if (std::filesystem::exists(data) && !std::filesystem::is_directory(data))
    throw InputError("--data", "'" + data + "' is not a directory (the store of nnm serve --data)");
  try {
    return store::JobStore(data);
  } catch (const std::filesystem::filesystem_error& e) {
    throw InputError("--data", "cannot open the store '" + data + "': " + e.code().message());
  }
}

}  // namespace

int run_import_command(const std::vector<std::string>& args) {
  std::string help;
  const std::optional<cli::Options> options = cli::parse_options(kSpec, args, help);
  if (!options) {
    std::cout << help;
    return 0;
  }
  std::vector<std::string> problems;
  const std::filesystem::path repo = NNM_SOURCE_DIR;
  const ModelRegistry models =
      ModelRegistry::scan(options->optional_value("models").value_or((repo / "meshes").string()), problems);
  const ModelEntry* model = models.find(options->value("model"));
  if (!model) throw InputError("--model", "no model '" + options->value("model") + "' in the models directory");
  const nlohmann::json result = read_json(options->value("result"), "--result", kMaxResultFileBytes);
  check_result(result, *model);
  const jobs::JobSpec job = design_job(read_json(options->value("spec"), "--spec", kMaxScenarioFileBytes), *model, "--spec");
  // The result answers exactly this spec: a later POST of the spec is served from it.
  if (design_job(result["spec"], *model, "--result: spec").canonical_json != job.canonical_json)
    throw InputError("--result", "spec: is not --spec once canonical (the result was computed from another spec)");
  store::JobStore store = open_store(options->optional_value("data").value_or("nnmlab-data"));
  const std::string hash = store::content_hash(job.kind + "\n" + job.canonical_json);
  if (const std::optional<std::int64_t> done = store.find_done(job.kind, hash, job.canonical_json)) {
    std::cout << *done << "\n";
    std::cerr << "nnm import: the store already has this design as job " << *done << "\n";
    return 0;
  }
  const std::int64_t id = store.create_job(job.kind, hash, job.canonical_json);
  store.finish(id, result.dump(), "imported from " + options->value("result"));
  std::cout << id << "\n";
  return 0;
}

}  // namespace nnm::app
