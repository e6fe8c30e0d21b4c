// Issue 10's peer benchmark: both backbones of the point-mass double pendulum (tests/fixtures/double_pendulum.json,
// q_eq = 0) from 1e-4 J to 2.6 J, by nnm (compute_modes, --max-points 200) and by AUTO-07p (collocation on the closed
// form of tests/bench/auto07p, one process per backbone, OpenMP on one thread), in the same run. Reports each side's
// fastest wall time of the iterations, their ratio, and the largest relative period error of each against an
// independent re-integration (Runge-Kutta-Fehlberg 7(8) on the closed form, checked against the engine's CRBA and RNEA
// at random states) at a few energies. Without AUTO-07p (or gfortran) it times nnm alone and says so in its label.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <boost/numeric/odeint.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "auto07p/double_pendulum_dynamics.h"
#include "engine/dynamics/dynamics.hpp"
#include "engine/modes/modes.hpp"
#include "support/child_process.hpp"
#include "support/fixtures.hpp"

namespace {

namespace fs = std::filesystem;
using State = std::array<double, 4>;  // (q1, q2, q1', q2')
using Clock = std::chrono::steady_clock;

constexpr double kMaxEnergy_J = 2.6;
constexpr int kMaxPoints = 200;
// nnm's points nearest these are re-integrated; c.double_pendulum labels AUTO's orbits at the same (UZR, UZSTOP).
constexpr std::array<double, 4> kCheckEnergies_J = {0.01, 0.5, 1.5, 2.6};

// ---- The closed form, and the engine it must agree with ----

// Largest difference of M, h + g and g between the closed form and the engine's CRBA and RNEA at 16 random states,
// relative to the largest entry. The URDF's 1e-14 kg m^2 point inertias differ from the closed form by 4e-14 of m l^2.
double closed_form_error_against_engine(const nnm::Model& model) {
  nnm::Data data(model);
  std::mt19937 rng(10);
  std::uniform_real_distribution<double> angle(-3.0, 3.0), rate(-5.0, 5.0);
  double error = 0.0;
  for (int trial = 0; trial < 16; ++trial) {
    const Eigen::Vector2d q(angle(rng), angle(rng)), v(rate(rng), rate(rng));
    Eigen::Matrix<double, 2, 2, Eigen::RowMajor> M;
    Eigen::Vector2d bias, gravity;
    dp_mass_matrix(q.data(), M.data());
    dp_bias_torque(q.data(), v.data(), bias.data());
    dp_gravity_torque(q.data(), gravity.data());
    const Eigen::MatrixXd M_engine = nnm::crba<double>(model, data, q);
    const Eigen::VectorXd bias_engine = nnm::nonlinear_effects<double>(model, data, q, v);
    const Eigen::VectorXd gravity_engine = nnm::gravity_torque<double>(model, data, q);
    error = std::max({error, (M - M_engine).cwiseAbs().maxCoeff() / M.cwiseAbs().maxCoeff(),
                      (bias - bias_engine).cwiseAbs().maxCoeff() / bias.cwiseAbs().maxCoeff(),
                      (gravity - gravity_engine).cwiseAbs().maxCoeff() / gravity.cwiseAbs().maxCoeff()});
  }
  return error;
}

// ---- The independent re-integration ----

template <class X>
void closed_form_rhs(const X& x, X& dx, double) {
  dx[0] = x[2];
  dx[1] = x[3];
  dp_acceleration(x.data(), x.data() + 2, 0.0, dx.data() + 2);
}

// Odeint on std::vector: with std::array its stepper's copy trips g++'s -Wuninitialized.
State flow(const State& x0, double duration_s) {
  namespace odeint = boost::numeric::odeint;
  using OdeState = std::vector<double>;
  OdeState x(x0.begin(), x0.end());
  odeint::integrate_adaptive(odeint::make_controlled<odeint::runge_kutta_fehlberg78<OdeState>>(1e-14, 1e-14),
                             closed_form_rhs<OdeState>, x, 0.0, duration_s, 1e-3);
  return {x[0], x[1], x[2], x[3]};
}

double dot(const State& a, const State& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]; }

// The time the orbit through x0 takes to return to the plane through x0 normal to the flow there, found by Newton from
// the solver's period (the return is transversal, so a few iterations converge to the integrator's accuracy).
double reintegrated_period_s(const State& x0, double period_guess_s) {
  State f0;
  closed_form_rhs(x0, f0, 0.0);
  double period_s = period_guess_s;
  for (int iteration = 0; iteration < 6; ++iteration) {
    const State x = flow(x0, period_s);
    State fx;
    closed_form_rhs(x, fx, 0.0);
    const State offset = {x[0] - x0[0], x[1] - x0[1], x[2] - x0[2], x[3] - x0[3]};
    const double step_s = -dot(f0, offset) / dot(f0, fx);
    period_s += step_s;
    if (std::abs(step_s) < 1e-14 * period_s) break;
  }
  return period_s;
}

double relative_period_error(const State& x0, double period_s) {
  const double reference_s = reintegrated_period_s(x0, period_s);
  return std::abs(period_s - reference_s) / reference_s;
}

// ---- nnm ----

nnm::ModesRequest nnm_request(const nnm::Robot& robot, int threads) {
  nnm::ModesRequest request;
  request.setup.sigma_rad = robot.sigma_default_rad;
  request.setup.q_eq_rad = Eigen::VectorXd::Zero(robot.dof());
  request.max_energy_J = kMaxEnergy_J;
  request.max_points = kMaxPoints;
  request.threads = threads;
  return request;
}

// Largest period error of nnm's points nearest the check energies, on both backbones (from the rest point q+).
double nnm_period_error(const nnm::ModesResult& result) {
  double error = 0.0;
  for (const nnm::GeneratorResult& generator : result.generators) {
    if (generator.points.empty()) throw std::runtime_error("nnm found no point on a backbone");
    for (const double energy_J : kCheckEnergies_J) {
      const auto nearest = std::min_element(generator.points.begin(), generator.points.end(), [&](auto& a, auto& b) {
        return std::abs(a.energy_J - energy_J) < std::abs(b.energy_J - energy_J);
      });
      const State x0 = {nearest->q_plus_rad(0), nearest->q_plus_rad(1), 0.0, 0.0};
      const double point_error = relative_period_error(x0, nearest->period_s);
      std::fprintf(stderr, "nnm  backbone %d  E = %.6f J  T = %.12f s  period error %.2e\n", generator.index,
                   nearest->energy_J, nearest->period_s, point_error);
      error = std::max(error, point_error);
    }
  }
  return error;
}

// ---- AUTO-07p ----

// The AUTO executables CMake built, one per backbone; none when it found no AUTO-07p, or when they are gone since.
std::vector<std::string> auto_executables() {
  std::vector<std::string> executables;
  std::istringstream list(NNM_AUTO07P_EXES);
  for (std::string path; std::getline(list, path, ',');) executables.push_back(path);
  const bool all_there =
      std::all_of(executables.begin(), executables.end(), [](auto& path) { return fs::exists(path); });
  return all_there ? executables : std::vector<std::string>();
}

// The environment with OpenMP on one thread: AUTO parallelizes over mesh intervals, and its idle threads spin on a
// busy machine (measured 1 to 3 s instead of 0.16 s with load 11 on 2 cores).
std::vector<std::string> auto_environment() {
  std::vector<std::string> environment = {"OMP_NUM_THREADS=1"};
  for (const std::string& entry : nnm::bench::current_environment())
    if (entry.rfind("OMP_NUM_THREADS=", 0) != 0) environment.push_back(entry);
  return environment;
}

// One labelled orbit of AUTO's solution file (fort.8).
struct AutoSolution {
  int point = 0;  // NTOT, the continuation step it was found at
  State x0{};     // the orbit's state at AUTO's t = 0 (anywhere on the orbit: AUTO's phase is integral)
  double energy_J = 0.0;
  double period_s = 0.0;
};

// fort.8: per solution a header (IBR NTOT ITP LAB NFPR ISW NTPL NAR NROWPR NTST NCOL NPAR ...), NTPL rows (t, U),
// ICP, RLDOT, NTPL rows of U', then PAR. Read by whitespace tokens: AUTO wraps long rows.
std::vector<AutoSolution> read_auto_solutions(const fs::path& fort8) {
  std::ifstream in(fort8);
  std::vector<AutoSolution> solutions;
  for (std::string line; std::getline(in, line);) {
    std::istringstream header_line(line);
    const std::vector<long> header{std::istream_iterator<long>(header_line), std::istream_iterator<long>()};
    if (header.size() < 12) throw std::runtime_error("unexpected fort.8 header: " + line);
    const long nfpr = header[4], ntpl = header[6], nar = header[7], npar = header[11];
    std::vector<std::string> tokens(ntpl * nar + 2 * nfpr + ntpl * (nar - 1) + npar);
    for (std::string& token : tokens) in >> token;
    if (!in) throw std::runtime_error("fort.8 ends inside a solution");
    in.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
    AutoSolution solution;
    solution.point = static_cast<int>(std::abs(header[1]));
    for (int i = 0; i < 4; ++i) solution.x0[i] = std::strtod(tokens[1 + i].c_str(), nullptr);
    const std::size_t par = tokens.size() - npar;
    solution.energy_J = std::strtod(tokens[par + 1].c_str(), nullptr);
    solution.period_s = std::strtod(tokens[par + 10].c_str(), nullptr);
    solutions.push_back(solution);
  }
  return solutions;
}

// AUTO's working directories (one per backbone, each with its fort.2), removed with their output at the end.
struct AutoRuns {
  fs::path scratch = nnm::test::process_scratch_dir("bench_auto07p");
  std::vector<std::string> executables = auto_executables();
  std::vector<std::string> environment = auto_environment();
  std::vector<fs::path> dirs;

  AutoRuns() {
    for (std::size_t k = 0; k < executables.size(); ++k) {
      dirs.push_back(scratch / ("backbone" + std::to_string(k + 1)));
      fs::create_directories(dirs.back());
      fs::copy_file(nnm::test::source_dir() / "tests/bench/auto07p/c.double_pendulum", dirs.back() / "fort.2",
                    fs::copy_options::overwrite_existing);
    }
  }
  AutoRuns(const AutoRuns&) = delete;
  AutoRuns& operator=(const AutoRuns&) = delete;
  ~AutoRuns() { fs::remove_all(scratch); }
};

// Largest period error of AUTO's orbits at the check energies on both backbones; AUTO's continuation steps into steps.
double auto_period_error(const AutoRuns& runs, int& steps) {
  double error = 0.0;
  steps = 0;
  for (std::size_t k = 0; k < runs.dirs.size(); ++k) {
    const std::vector<AutoSolution> solutions = read_auto_solutions(runs.dirs[k] / "fort.8");
    if (solutions.empty() || solutions.back().energy_J < kMaxEnergy_J - 1e-6)
      throw std::runtime_error("AUTO's backbone " + std::to_string(k + 1) + " did not reach 2.6 J");
    steps += solutions.back().point;
    for (const AutoSolution& solution : solutions) {
      // Only the orbits labelled at the check energies: the first label (EP, 1e-4 J) is STPNT's guess, uncorrected.
      if (std::none_of(kCheckEnergies_J.begin(), kCheckEnergies_J.end(),
                       [&](double energy_J) { return std::abs(solution.energy_J - energy_J) < 1e-3 * energy_J; }))
        continue;
      const double solution_error = relative_period_error(solution.x0, solution.period_s);
      std::fprintf(stderr, "AUTO backbone %zu  E = %.6f J  T = %.12f s  period error %.2e\n", k + 1, solution.energy_J,
                   solution.period_s, solution_error);
      error = std::max(error, solution_error);
    }
  }
  return error;
}

// Wall and CPU time of a run; the CPU time tells the work apart from the shared machine's waiting.
struct Timing {
  double wall_s = INFINITY;
  double cpu_s = INFINITY;
  // Since the process started: wall time on the steady clock, CPU time of all its threads.
  static Timing now() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return {std::chrono::duration<double>(Clock::now().time_since_epoch()).count(), nnm::bench::cpu_seconds(usage)};
  }
  Timing operator-(const Timing& start) const { return {wall_s - start.wall_s, cpu_s - start.cpu_s}; }
  // The fastest of the iterations, wall and CPU each on its own.
  void keep_faster(const Timing& run) {
    wall_s = std::min(wall_s, run.wall_s);
    cpu_s = std::min(cpu_s, run.cpu_s);
  }
};

// Both AUTO backbones one after the other: wall time, and CPU time of the AUTO processes.
Timing run_autos(const AutoRuns& runs) {
  const Timing start = Timing::now();
  double cpu_s = 0.0;
  for (std::size_t k = 0; k < runs.dirs.size(); ++k)
    cpu_s += nnm::bench::run_child(runs.executables[k], {}, runs.dirs[k], "auto.log", runs.environment).cpu_s;
  return {(Timing::now() - start).wall_s, cpu_s};
}

void report_auto(benchmark::State& state, const AutoRuns& auto_runs, const Timing& nnm_best, const Timing& auto_best) {
  int auto_steps = 0;
  const double auto_error = auto_period_error(auto_runs, auto_steps);
  state.counters["auto_period_err"] = auto_error;
  state.counters["auto_ms"] = 1e3 * auto_best.wall_s;
  state.counters["auto_cpu_ms"] = 1e3 * auto_best.cpu_s;
  state.counters["auto_points"] = auto_steps;
  state.counters["nnm_over_auto"] = nnm_best.wall_s / auto_best.wall_s;
  state.counters["nnm_over_auto_cpu"] = nnm_best.cpu_s / auto_best.cpu_s;
  std::fprintf(stderr, "nnm %.1f ms (CPU %.1f), AUTO-07p %.1f ms (CPU %.1f): nnm / AUTO = %.2f wall, %.2f CPU\n",
               1e3 * nnm_best.wall_s, 1e3 * nnm_best.cpu_s, 1e3 * auto_best.wall_s, 1e3 * auto_best.cpu_s,
               nnm_best.wall_s / auto_best.wall_s, nnm_best.cpu_s / auto_best.cpu_s);
  if (std::max(auto_error, state.counters["nnm_period_err"].value) > 1e-7) state.SetLabel("a period error above 1e-7");
}

void BM_DoublePendulumBackbones(benchmark::State& state) {
  const nnm::Robot robot = nnm::load_robot(nnm::test::source_dir() / "tests/fixtures/double_pendulum.json");
  const double equation_error = closed_form_error_against_engine(robot.rigid);
  if (equation_error > 1e-12) {
    state.SkipWithError("the closed-form double pendulum disagrees with the engine's CRBA/RNEA");
    return;
  }
  const nnm::ModesRequest request = nnm_request(robot, static_cast<int>(state.range(0)));
  const AutoRuns auto_runs;
  Timing nnm_best, auto_best;
  nnm::ModesResult result;
  try {
    for (auto _ : state) {
      const Timing nnm_start = Timing::now();
      result = nnm::compute_modes(robot, request);
      const Timing nnm_run = Timing::now() - nnm_start;
      const Timing auto_run = run_autos(auto_runs);
      state.SetIterationTime(nnm_run.wall_s);
      nnm_best.keep_faster(nnm_run);
      auto_best.keep_faster(auto_run);
    }
    state.counters["closed_form_error"] = equation_error;
    state.counters["nnm_ms"] = 1e3 * nnm_best.wall_s;
    state.counters["nnm_cpu_ms"] = 1e3 * nnm_best.cpu_s;
    state.counters["nnm_points"] = result.points;
    state.counters["nnm_period_err"] = nnm_period_error(result);
    if (auto_runs.dirs.empty())
      state.SetLabel("AUTO-07p not installed (Debian auto-07p, gfortran): nnm alone, no ratio");
    else
      report_auto(state, auto_runs, nnm_best, auto_best);
  } catch (const std::exception& error) {  // AUTO failed or its output is not what this reads
    state.SkipWithError(error.what());
  }
}

BENCHMARK(BM_DoublePendulumBackbones)
    ->Arg(1)
    ->Arg(0)
    ->ArgName("nnm_threads")
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
