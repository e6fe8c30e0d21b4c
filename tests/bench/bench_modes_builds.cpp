// Issue 10's modes speed against an earlier build, in one run: `nnm modes` of candidate 1 (all generators, defaults) and
// of the 7-DOF fixture (iiwa 14, preset "bent", 2 J, 40 points) by this build's nnm and by an older one (the path in
// NNM_OLD_BINARY, e.g. a build of 8894f7b; without it the cases are skipped, saying so), alternated, fastest of the
// iterations. Each case also runs this build with a step cap (--max-step) that puts about as many points on the
// generators as the old build's defaults did, so that the work compared is the same. Counters: both builds' wall and
// CPU time, their points, whether every generator ends for the same reason, and the largest relative difference of
// the periods at equal energy (the old periods interpolated by a cubic through the four old points nearest in energy).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/child_process.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct Case {
  const char* name;
  std::vector<std::string> args;  // both builds
  const char* same_density_step;  // this build's --max-step for about the old build's point count
};

const std::vector<Case>& cases() {
  static const std::vector<Case> all = {
      {"candidate1", {"--model", NNM_SOURCE_DIR "/meshes/david_arm/david_arm.json", "--preset", "candidate 1"}, "0.016"},
      {"iiwa",
       {"--model", NNM_SOURCE_DIR "/tests/fixtures/iiwa14_elastic.json", "--preset", "bent", "--max-energy", "2",
        "--max-points", "40"},
       "0.006"},
  };
  return all;
}

struct Run {
  nnm::bench::ChildTiming fastest{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  json result;
};

// One run into run.result; its wall time is returned, the fastest kept in run.fastest.
double run_into(Run& run, const std::string& binary, std::vector<std::string> args, const fs::path& dir) {
  args.insert(args.begin(), "modes");
  args.insert(args.end(), {"--out", (dir / "result.json").string()});
  const nnm::bench::ChildTiming t = nnm::bench::run_child(binary, args, dir, "nnm.log", nnm::bench::current_environment());
  run.fastest.wall_s = std::min(run.fastest.wall_s, t.wall_s);
  run.fastest.cpu_s = std::min(run.fastest.cpu_s, t.cpu_s);
  run.result = json::parse(std::ifstream(dir / "result.json"));
  return t.wall_s;
}

int points(const json& result) {
  int total = 0;
  for (const json& g : result["generators"]) total += static_cast<int>(g["points"].size());
  return total;
}

bool same_stop_reasons(const json& a, const json& b) {
  if (a["generators"].size() != b["generators"].size()) return false;
  for (std::size_t k = 0; k < a["generators"].size(); ++k)
    if (a["generators"][k]["stop_reason"] != b["generators"][k]["stop_reason"]) return false;
  return true;
}

// The old period at energy E: Lagrange's cubic through the four old points nearest E in energy (a generator's energy
// rises monotonically on these setups).
double interpolated_period(const std::vector<std::pair<double, double>>& old_points, double energy_J) {
  const auto upper = std::lower_bound(old_points.begin(), old_points.end(), std::make_pair(energy_J, -std::numeric_limits<double>::infinity()));
  const long first = std::clamp<long>(upper - old_points.begin() - 2, 0, static_cast<long>(old_points.size()) - 4);
  double period = 0.0;
  for (long i = first; i < first + 4; ++i) {
    double weight = 1.0;
    for (long j = first; j < first + 4; ++j)
      if (j != i) weight *= (energy_J - old_points[j].first) / (old_points[i].first - old_points[j].first);
    period += weight * old_points[i].second;
  }
  return period;
}

// Largest |T_new / T_old(E) - 1| over the new points inside each old generator's energy range.
double max_period_difference(const json& old_result, const json& new_result) {
  double largest = 0.0;
  for (std::size_t k = 0; k < old_result["generators"].size() && k < new_result["generators"].size(); ++k) {
    std::vector<std::pair<double, double>> old_points;
    for (const json& p : old_result["generators"][k]["points"]) old_points.emplace_back(p["energy"], p["period"]);
    std::sort(old_points.begin(), old_points.end());
    if (old_points.size() < 4) continue;
    for (const json& p : new_result["generators"][k]["points"]) {
      const double energy = p["energy"];
      if (energy < old_points.front().first || energy > old_points.back().first) continue;
      largest = std::max(largest, std::abs(p["period"].get<double>() / interpolated_period(old_points, energy) - 1.0));
    }
  }
  return largest;
}

void BM_ModesAgainstOldBuild(benchmark::State& state, const Case& c, bool same_density) {
  const char* old_binary = std::getenv("NNM_OLD_BINARY");
  if (old_binary == nullptr || !fs::exists(old_binary)) {
    state.SkipWithError("set NNM_OLD_BINARY to an older build's nnm (e.g. of 8894f7b) to compare with it");
    for (auto _ : state) {
    }
    return;
  }
  const fs::path dir = fs::temp_directory_path() / ("nnm_bench_modes_builds_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::vector<std::string> new_args = c.args;
  if (same_density) new_args.insert(new_args.end(), {"--max-step", c.same_density_step});
  Run old_run, new_run;
  for (auto _ : state) {
    run_into(old_run, old_binary, c.args, dir);
    state.SetIterationTime(run_into(new_run, NNM_BINARY, new_args, dir));
  }
  fs::remove_all(dir);
  state.counters["old_wall_s"] = old_run.fastest.wall_s;
  state.counters["new_wall_s"] = new_run.fastest.wall_s;
  state.counters["old_cpu_s"] = old_run.fastest.cpu_s;
  state.counters["new_cpu_s"] = new_run.fastest.cpu_s;
  state.counters["speedup_wall"] = old_run.fastest.wall_s / new_run.fastest.wall_s;
  state.counters["speedup_cpu"] = old_run.fastest.cpu_s / new_run.fastest.cpu_s;
  state.counters["old_points"] = points(old_run.result);
  state.counters["new_points"] = points(new_run.result);
  state.counters["same_stop_reasons"] = same_stop_reasons(old_run.result, new_run.result) ? 1 : 0;
  state.counters["max_period_rel_diff"] = max_period_difference(old_run.result, new_run.result);
}

const bool registered = [] {
  for (const Case& c : cases())
    for (const bool same_density : {false, true})
      benchmark::RegisterBenchmark((std::string("BM_ModesAgainstOldBuild/") + c.name +
                                    (same_density ? "/old_density" : "/defaults"))
                                       .c_str(),
                                   BM_ModesAgainstOldBuild, c, same_density)
          ->UseManualTime()
          ->Iterations(3)
          ->Unit(benchmark::kMillisecond);
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
