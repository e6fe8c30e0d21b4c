// Rigid-body dynamics timings: nnm's CRBA, RNEA, ABA and forward-dynamics Jacobian (analytical, and by AD as before) on
// the David-like arm (4 DOF) and the iiwa (7 DOF), beside KDL's forward dynamics route (ChainDynParam mass + Coriolis +
// gravity, then an LDLT solve).
// Each iteration takes the next of 64 random states, so no timing rests on one lucky configuration.
#include <benchmark/benchmark.h>

#include <kdl/chaindynparam.hpp>

#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Cholesky>

#include "engine/dynamics/dynamics.hpp"
#include "engine/model/urdf_loader.hpp"
#include "support/dynamics_cases.hpp"
#include "support/kdl_from_urdf.hpp"

namespace {

using nnm::test::random_configuration;
using nnm::test::random_vector;

constexpr int kStates = 64;

struct State {
  Eigen::VectorXd q, v, tau;
};

// A robot as nnm's Model and KDL chain, with a fixed set of random states.
struct Robot {
  std::string label;
  nnm::Model model;
  nnm::test::KdlRobot kdl;
  KDL::Chain chain;
  std::vector<State> states;
};

std::unique_ptr<Robot> load_robot(const std::string& label, const std::string& urdf_name) {
  const std::filesystem::path urdf = nnm::test::robot_urdf(urdf_name);
  if (urdf.empty()) return nullptr;
  auto robot = std::make_unique<Robot>();
  robot->label = label;
  robot->model = nnm::load_urdf_file(urdf);
  robot->kdl = nnm::test::kdl_robot_from_urdf(urdf);
  robot->chain = nnm::test::kdl_chain(robot->kdl, robot->kdl.deepest_link);
  std::mt19937 rng(1);
  const int n = robot->model.dof();
  for (int k = 0; k < kStates; ++k)
    robot->states.push_back({random_configuration(robot->model, rng), random_vector(n, 2.0, rng), random_vector(n, 10.0, rng)});
  return robot;
}

void register_robot(const Robot& robot) {
  const nnm::Model& model = robot.model;
  const std::vector<State>& states = robot.states;
  auto add = [&](const std::string& name, std::function<void(benchmark::State&)> body) {
    benchmark::RegisterBenchmark((name + "/" + robot.label).c_str(), body);
  };
  add("crba", [&model, &states](benchmark::State& s) {
    nnm::Data data(model);
    int k = 0;
    for (auto _ : s) benchmark::DoNotOptimize(nnm::crba(model, data, states[k++ % kStates].q).data());
  });
  add("rnea", [&model, &states](benchmark::State& s) {
    nnm::Data data(model);
    int k = 0;
    for (auto _ : s) {
      const State& x = states[k++ % kStates];
      benchmark::DoNotOptimize(nnm::rnea(model, data, x.q, x.v, x.tau).data());
    }
  });
  add("aba", [&model, &states](benchmark::State& s) {
    nnm::Data data(model);
    int k = 0;
    for (auto _ : s) {
      const State& x = states[k++ % kStates];
      benchmark::DoNotOptimize(nnm::aba(model, data, x.q, x.v, x.tau).data());
    }
  });
  add("forward_dynamics_derivatives", [&model, &states](benchmark::State& s) {
    nnm::ForwardDynamicsDerivativesData work(model);
    int k = 0;
    for (auto _ : s) {
      const State& x = states[k++ % kStates];
      benchmark::DoNotOptimize(nnm::forward_dynamics_derivatives(model, work, x.q, x.v, x.tau).dqdd_dq.data());
    }
  });
  add("forward_dynamics_derivatives_ad", [&model, &states](benchmark::State& s) {
    nnm::ForwardDynamicsDerivativesAdData work(model);
    int k = 0;
    for (auto _ : s) {
      const State& x = states[k++ % kStates];
      benchmark::DoNotOptimize(nnm::forward_dynamics_derivatives_ad(model, work, x.q, x.v, x.tau).dqdd_dq.data());
    }
  });
  add("kdl_forward_dynamics_ldlt", [&robot, &model, &states](benchmark::State& s) {
    const KDL::Vector gravity(model.gravity_W.x(), model.gravity_W.y(), model.gravity_W.z());
    KDL::ChainDynParam dyn(robot.chain, gravity);
    const unsigned int n = robot.chain.getNrOfJoints();
    KDL::JntArray q(n), v(n), coriolis(n), gravity_torque(n);
    KDL::JntSpaceInertiaMatrix M(n);
    Eigen::LDLT<Eigen::MatrixXd> ldlt(n);
    Eigen::VectorXd qdd(n);
    int k = 0;
    for (auto _ : s) {
      const State& x = states[k++ % kStates];
      q.data = x.q;
      v.data = x.v;
      dyn.JntToMass(q, M);
      dyn.JntToCoriolis(q, v, coriolis);
      dyn.JntToGravity(q, gravity_torque);
      qdd = ldlt.compute(M.data).solve(x.tau - coriolis.data - gravity_torque.data);
      benchmark::DoNotOptimize(qdd.data());
    }
  });
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  std::vector<std::unique_ptr<Robot>> robots;
  robots.push_back(load_robot("david_arm_4dof", "david_arm"));
  robots.push_back(load_robot("iiwa14_7dof", "iiwa14"));
  for (const auto& robot : robots)
    if (robot) register_robot(*robot);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
