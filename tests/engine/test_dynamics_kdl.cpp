// engine/dynamics in double precision: against orocos-kdl (chains built straight from urdfdom, fixed joints kept as
// separate KDL segments, so the loader's fixed-link merge is checked too), and against its own exact identities.
//
// Tolerance 1e-10 (relative, Frobenius norm) against KDL: both sides start from the same doubles (urdfdom's parse) and
// evaluate O(n) compositions of O(1) quantities, so their rounding differs by about n * cond * eps ~ 1e-14; any
// modelling slip (an inertia in the wrong frame, a missing Huygens-Steiner term, a sign) shows at 1e-4 or more.
#include <gtest/gtest.h>

#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/treeidsolver_recursive_newton_euler.hpp>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <new>
#include <random>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "engine/dynamics/dynamics.hpp"
#include "engine/model/urdf_loader.hpp"
#include "support/dynamics_cases.hpp"
#include "support/kdl_from_urdf.hpp"

// Counts heap allocations while enabled, to check that the algorithms allocate nothing after Data is built.
namespace {
std::atomic<bool> g_count_allocations{false};
std::atomic<long> g_allocations{0};
}  // namespace

// GCC pairs the malloc in the replacement new with this free as if the built-in new were used.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  if (g_count_allocations.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace nnm {
namespace {

using test::random_configuration;
using test::random_vector;
using test::relative_error;

constexpr double kKdlTolerance = 1e-10;
constexpr int kConfigurations = 50;

KDL::JntArray to_kdl(const Eigen::VectorXd& x) {
  KDL::JntArray a(static_cast<unsigned int>(x.size()));
  a.data = x;
  return a;
}

Eigen::Matrix4d to_matrix(const KDL::Frame& X) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T(r, c) = X.M(r, c);
    T(r, 3) = X.p(r);
  }
  return T;
}

Eigen::Matrix4d to_matrix(const RigidTransform<double>& X) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = X.rotation;
  T.topRightCorner<3, 1>() = X.translation;
  return T;
}

// One robot, as nnm's Model and as the KDL chain from the URDF root to its deepest link.
class KdlComparison : public testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    const std::filesystem::path urdf = test::robot_urdf(GetParam());
    if (urdf.empty()) GTEST_SKIP() << "URDF for " << GetParam() << " not present (shared fixture or meshes/david_arm)";
    model_ = load_urdf_file(urdf);
    kdl_ = test::kdl_robot_from_urdf(urdf);
    chain_ = test::kdl_chain(kdl_, kdl_.deepest_link);
    std::vector<std::string> joints;
    for (const Body& body : model_.bodies) joints.push_back(body.joint_name);
    ASSERT_EQ(test::kdl_joint_names(chain_), joints) << "the model's q order must be the chain's joint order";
  }

  Model model_;
  test::KdlRobot kdl_;
  KDL::Chain chain_;
  std::mt19937 rng_{20261213};
};

TEST_P(KdlComparison, MassMatrixGravityAndNonlinearEffects) {
  Data data(model_);
  const KDL::Vector gravity(model_.gravity_W.x(), model_.gravity_W.y(), model_.gravity_W.z());
  KDL::ChainDynParam dyn(chain_, gravity);
  const unsigned int n = chain_.getNrOfJoints();
  KDL::JntSpaceInertiaMatrix M_kdl(n);
  KDL::JntArray g_kdl(n), c_kdl(n);
  for (int k = 0; k < kConfigurations; ++k) {
    const Eigen::VectorXd q = random_configuration(model_, rng_);
    const Eigen::VectorXd v = random_vector(model_.dof(), 2.0, rng_);
    ASSERT_EQ(dyn.JntToMass(to_kdl(q), M_kdl), 0);
    ASSERT_EQ(dyn.JntToGravity(to_kdl(q), g_kdl), 0);
    ASSERT_EQ(dyn.JntToCoriolis(to_kdl(q), to_kdl(v), c_kdl), 0);
    EXPECT_LT(relative_error(crba(model_, data, q), M_kdl.data), kKdlTolerance) << "q = " << q.transpose();
    EXPECT_LT(relative_error(gravity_torque(model_, data, q), g_kdl.data), kKdlTolerance) << "q = " << q.transpose();
    EXPECT_LT(relative_error(nonlinear_effects(model_, data, q, v), c_kdl.data + g_kdl.data), kKdlTolerance)
        << "q = " << q.transpose() << ", v = " << v.transpose();
    EXPECT_LT(relative_error(coriolis_matrix(model_, data, q, v) * v, c_kdl.data), kKdlTolerance)
        << "q = " << q.transpose() << ", v = " << v.transpose();
  }
}

TEST_P(KdlComparison, FramePlacementsAndJacobiansOfEveryChainLink) {
  Data data(model_);
  KDL::ChainFkSolverPos_recursive fk(chain_);
  KDL::ChainJntToJacSolver jacobian_solver(chain_);
  KDL::Frame X_kdl;
  KDL::Jacobian J_kdl(chain_.getNrOfJoints());
  for (int k = 0; k < kConfigurations; ++k) {
    const Eigen::VectorXd q = random_configuration(model_, rng_);
    for (unsigned int s = 0; s < chain_.getNrOfSegments(); ++s) {
      const std::string& link = chain_.getSegment(s).getName();
      const int frame = model_.frame_index(link);
      ASSERT_GE(frame, 0) << "no model frame for link " << link;
      ASSERT_EQ(fk.JntToCart(to_kdl(q), X_kdl, static_cast<int>(s) + 1), 0);
      EXPECT_LT(relative_error(to_matrix(frame_placement(model_, data, q, frame)), to_matrix(X_kdl)), kKdlTolerance)
          << link << " at q = " << q.transpose();
      ASSERT_EQ(jacobian_solver.JntToJac(to_kdl(q), J_kdl, static_cast<int>(s) + 1), 0);
      // Links before the first joint have J = 0: compare absolutely against a unit scale there.
      const Eigen::MatrixXd J = frame_jacobian(model_, data, q, frame);
      EXPECT_LT((J - J_kdl.data).norm() / std::max(J_kdl.data.norm(), 1.0), kKdlTolerance)
          << link << " at q = " << q.transpose();
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, KdlComparison, testing::Values("iiwa14", "david_arm", "david_arm_hammer"));

class TreeModel : public testing::Test {
 protected:
  void SetUp() override {
    model_ = load_urdf_string(test::kTreeUrdf, std::filesystem::temp_directory_path());
    kdl_ = test::kdl_robot_from_urdf_string(test::kTreeUrdf);
  }

  Model model_;
  test::KdlRobot kdl_;
  std::mt19937 rng_{7};
};

TEST_F(TreeModel, RneaMatchesKdlTreeSolver) {
  ASSERT_EQ(model_.dof(), 4);
  // KDL numbers tree joints in its own order: map them by name.
  std::vector<int> kdl_index(model_.dof());
  for (const auto& [name, element] : kdl_.tree.getSegments()) {
    const KDL::Joint& joint = GetTreeElementSegment(element).getJoint();
    if (joint.getType() == KDL::Joint::Fixed) continue;
    const int body = model_.body_index_of_joint(joint.getName());
    ASSERT_GE(body, 0) << joint.getName();
    kdl_index[body] = static_cast<int>(GetTreeElementQNr(element));
  }
  auto to_kdl_order = [&](const Eigen::VectorXd& x) {
    KDL::JntArray a(static_cast<unsigned int>(x.size()));
    for (int i = 0; i < model_.dof(); ++i) a(kdl_index[i]) = x(i);
    return a;
  };
  Data data(model_);
  KDL::TreeIdSolver_RNE solver(kdl_.tree, KDL::Vector(model_.gravity_W.x(), model_.gravity_W.y(), model_.gravity_W.z()));
  KDL::JntArray tau_kdl(static_cast<unsigned int>(model_.dof()));
  for (int k = 0; k < kConfigurations; ++k) {
    const Eigen::VectorXd q = random_configuration(model_, rng_);
    const Eigen::VectorXd v = random_vector(model_.dof(), 2.0, rng_);
    const Eigen::VectorXd a = random_vector(model_.dof(), 5.0, rng_);
    ASSERT_EQ(solver.CartToJnt(to_kdl_order(q), to_kdl_order(v), to_kdl_order(a), KDL::WrenchMap(), tau_kdl), 0);
    Eigen::VectorXd tau_reference(model_.dof());
    for (int i = 0; i < model_.dof(); ++i) tau_reference(i) = tau_kdl(kdl_index[i]);
    EXPECT_LT(relative_error(rnea(model_, data, q, v, a), tau_reference), kKdlTolerance) << "q = " << q.transpose();
  }
}

// ABA against the independent route qdd = M^-1 (tau - h) by LDLT, on a tree and on every arm. The error bound is
// cond(M) * n * eps; asserting cond(M) < 1e5 makes 1e-10 a bound with margin, not a fit.
void expect_aba_matches_ldlt(const Model& model, std::mt19937& rng) {
  Data data(model);
  for (int k = 0; k < kConfigurations; ++k) {
    const Eigen::VectorXd q = random_configuration(model, rng);
    const Eigen::VectorXd v = random_vector(model.dof(), 2.0, rng);
    const Eigen::VectorXd tau = random_vector(model.dof(), 20.0, rng);
    const Eigen::MatrixXd M = crba(model, data, q);
    const Eigen::VectorXd eigenvalues = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues();
    ASSERT_GT(eigenvalues.minCoeff(), 0.0) << "M must be positive definite";
    ASSERT_LT(eigenvalues.maxCoeff() / eigenvalues.minCoeff(), 1e5);
    const Eigen::VectorXd h = nonlinear_effects(model, data, q, v);
    const Eigen::VectorXd qdd_reference = M.ldlt().solve(tau - h);
    EXPECT_LT(relative_error(aba(model, data, q, v, tau), qdd_reference), 1e-10) << "q = " << q.transpose();
  }
}

TEST_F(TreeModel, AbaMatchesLdltSolve) { expect_aba_matches_ldlt(model_, rng_); }

TEST_P(KdlComparison, AbaMatchesLdltSolve) { expect_aba_matches_ldlt(model_, rng_); }

// RNEA is linear in a: rnea(q, v, a) = M a + h, and its special cases are the named functions. Same operations up to
// ordering on both sides: 1e-12.
TEST_F(TreeModel, RneaIsMassMatrixTimesAccelerationPlusNonlinearEffects) {
  Data data(model_);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model_.dof());
  for (int k = 0; k < kConfigurations; ++k) {
    const Eigen::VectorXd q = random_configuration(model_, rng_);
    const Eigen::VectorXd v = random_vector(model_.dof(), 2.0, rng_);
    const Eigen::VectorXd a = random_vector(model_.dof(), 5.0, rng_);
    const Eigen::VectorXd tau = rnea(model_, data, q, v, a);
    const Eigen::MatrixXd M = crba(model_, data, q);
    const Eigen::VectorXd h = nonlinear_effects(model_, data, q, v);
    EXPECT_LT(relative_error(tau, M * a + h), 1e-12);
    EXPECT_LT(relative_error(h, rnea(model_, data, q, v, zero)), 1e-12);
    const Eigen::VectorXd g = gravity_torque(model_, data, q);
    EXPECT_LT(relative_error(g, rnea(model_, data, q, zero, zero)), 1e-12);
    EXPECT_LT(relative_error(coriolis_matrix(model_, data, q, v) * v, h - g), 1e-12);
    // T = 1/2 v^T M v from body velocities and from the joint-space matrix.
    EXPECT_NEAR(kinetic_energy(model_, data, q, v), 0.5 * v.dot(M * v), 1e-12 * v.dot(M * v));
  }
}

// The Data workspace is sized once: the algorithms then never touch the heap.
TEST_F(TreeModel, AlgorithmsDoNotAllocate) {
  Data data(model_);
  ForwardDynamicsDerivativesData derivatives_work(model_);
  const Eigen::VectorXd q = random_configuration(model_, rng_);
  const Eigen::VectorXd v = random_vector(model_.dof(), 2.0, rng_);
  const Eigen::VectorXd a = random_vector(model_.dof(), 5.0, rng_);
  g_allocations = 0;
  g_count_allocations = true;
  forward_kinematics(model_, data, q);
  frame_placement(model_, data, q, model_.frame_index("l3a"));
  frame_jacobian(model_, data, q, model_.frame_index("l2b_tool"));
  rnea(model_, data, q, v, a);
  gravity_torque(model_, data, q);
  nonlinear_effects(model_, data, q, v);
  crba(model_, data, q);
  aba(model_, data, q, v, a);
  coriolis_matrix(model_, data, q, v);
  kinetic_energy(model_, data, q, v);
  gravity_potential_energy(model_, data, q);
  forward_dynamics_derivatives(model_, derivatives_work, q, v, a);
  g_count_allocations = false;
  EXPECT_EQ(g_allocations.load(), 0);
}

}  // namespace
}  // namespace nnm
