// The real robots shipped under meshes/ (the iiwa 14 and the Panda, series-elastic) against orocos-kdl: the
// equilibrium, the linear modes from an eigen-solve of KDL's M and g, and one brake orbit of generator 1 re-integrated
// with KDL's dynamics, which must come to rest at q- after half a period and back at q+ after a whole one.
//
// Tolerances:
// - theta_0 = q_eq + K^-1 g(q_eq): g agrees with KDL to ~1e-14 relative (test_dynamics_kdl), K >= 200 N m/rad, so
//   1e-12 rad is ~100x the rounding.
// - Frequencies, 1e-8 relative: dg/dq here is a central difference with h = 1e-5 rad, whose error is
//   |g| eps / h + h^2 |g'''| / 6 ~ 1e-9 N m/rad against stiffnesses >= 200 N m/rad, i.e. <= 1e-11 on omega^2; the
//   margin covers the eigen-solve's cond-dependent rounding.
// - The orbit: the shooting's residual is < 1e-9 rad/s at T/2 (ContinuationOptions::residual_tol_rad_s, CVODES rtol
//   1e-12); RK4 with omega h < 1e-3 adds ~(omega h)^4 omega T |q| < 1e-12 (checked by step halving below). So the
//   re-integrated rest is asserted to 1e-8 rad/s and the turning points to 1e-9 rad: 10x the shooting's own bounds.
#include <gtest/gtest.h>

#include <kdl/chaindynparam.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <fstream>
#include <nlohmann/json.hpp>

#include "engine/modes/modes.hpp"
#include "support/fixtures.hpp"
#include "support/kdl_from_urdf.hpp"

namespace nnm {
namespace {

// The link dynamics with motors locked at theta_0, all from KDL: M(q) q'' + C(q, q') q' + g(q) = K (theta_0 - q).
class KdlLockedArm {
 public:
  KdlLockedArm(const KDL::Chain& chain, const Eigen::Vector3d& gravity_W, Eigen::VectorXd k_Nm_rad)
      : dyn_(chain, KDL::Vector(gravity_W.x(), gravity_W.y(), gravity_W.z())), k_Nm_rad_(std::move(k_Nm_rad)),
        n_(static_cast<unsigned int>(k_Nm_rad_.size())), M_(n_), q_(n_), qd_(n_), g_(n_), c_(n_) {}

  int dof() const { return static_cast<int>(n_); }
  const Eigen::VectorXd& k_Nm_rad() const { return k_Nm_rad_; }

  Eigen::MatrixXd mass_matrix(const Eigen::VectorXd& q) {
    q_.data = q;
    EXPECT_EQ(dyn_.JntToMass(q_, M_), 0);
    return M_.data;
  }
  Eigen::VectorXd gravity(const Eigen::VectorXd& q) {
    q_.data = q;
    EXPECT_EQ(dyn_.JntToGravity(q_, g_), 0);
    return g_.data;
  }
  // d g / d q by central differences (see the tolerance note above).
  Eigen::MatrixXd gravity_jacobian(const Eigen::VectorXd& q) {
    constexpr double h_rad = 1e-5;
    Eigen::MatrixXd G(n_, n_);
    for (unsigned int j = 0; j < n_; ++j) {
      Eigen::VectorXd plus = q, minus = q;
      plus(j) += h_rad;
      minus(j) -= h_rad;
      G.col(j) = (gravity(plus) - gravity(minus)) / (2.0 * h_rad);
    }
    return G;
  }
  // (q', q'') of the state x = (q, q').
  Eigen::VectorXd rate(const Eigen::VectorXd& x, const Eigen::VectorXd& theta0_rad) {
    q_.data = x.head(n_);
    qd_.data = x.tail(n_);
    EXPECT_EQ(dyn_.JntToMass(q_, M_), 0);
    EXPECT_EQ(dyn_.JntToCoriolis(q_, qd_, c_), 0);
    EXPECT_EQ(dyn_.JntToGravity(q_, g_), 0);
    const Eigen::VectorXd tau = k_Nm_rad_.cwiseProduct(theta0_rad - q_.data) - c_.data - g_.data;
    Eigen::VectorXd xd(2 * n_);
    xd << qd_.data, M_.data.ldlt().solve(tau);
    return xd;
  }
  // Classical RK4 over duration_s in `steps` steps from x0.
  Eigen::VectorXd integrate(Eigen::VectorXd x, const Eigen::VectorXd& theta0_rad, double duration_s, int steps) {
    const double h = duration_s / steps;
    for (int s = 0; s < steps; ++s) {
      const Eigen::VectorXd k1 = rate(x, theta0_rad);
      const Eigen::VectorXd k2 = rate(x + 0.5 * h * k1, theta0_rad);
      const Eigen::VectorXd k3 = rate(x + 0.5 * h * k2, theta0_rad);
      const Eigen::VectorXd k4 = rate(x + h * k3, theta0_rad);
      x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    return x;
  }

 private:
  KDL::ChainDynParam dyn_;
  Eigen::VectorXd k_Nm_rad_;
  unsigned int n_;
  KDL::JntSpaceInertiaMatrix M_;
  KDL::JntArray q_, qd_, g_, c_;
};

// The per-joint linear stiffnesses as the model file writes them (elastic.default.k, an array): read here, not by
// the engine's parser, so that a slip there shows.
Eigen::VectorXd stiffness_from_file(const std::filesystem::path& model_file) {
  std::ifstream file(model_file);
  const nlohmann::json json = nlohmann::json::parse(file);
  const auto& element = json.at("elastic").at("default");
  EXPECT_EQ(element.at("type"), "linear");
  EXPECT_EQ(json.at("elastic").size(), 1u) << "only a default element is read here";
  const std::vector<double> k = element.at("k").get<std::vector<double>>();
  return Eigen::Map<const Eigen::VectorXd>(k.data(), static_cast<Eigen::Index>(k.size()));
}

class ShippedModel : public testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    model_file_ = test::source_dir() / "meshes" / GetParam();
    robot_ = load_robot(model_file_);
    kdl_ = test::kdl_robot_from_urdf(robot_.urdf_path);
    chain_ = test::kdl_chain(kdl_, kdl_.deepest_link);
    std::vector<std::string> joints;
    for (const Body& body : robot_.rigid.bodies) joints.push_back(body.joint_name);
    ASSERT_EQ(test::kdl_joint_names(chain_), joints) << "the model's q order must be the chain's joint order";
    arm_.emplace(chain_, robot_.rigid.gravity_W, stiffness_from_file(model_file_));
    ASSERT_EQ(arm_->dof(), robot_.dof());
  }

  // Equilibrium, linear modes and generator 1 up to its sixth point (E ~ 0.1 J) at the model's first preset.
  ModesResult modes() const {
    const Preset& preset = robot_.presets.at(0);
    ModesRequest request;
    request.setup.sigma_rad = preset.sigma_rad;
    request.setup.q_eq_rad = preset.q_eq_rad;
    request.generators = {1};
    request.max_energy_J = 1.0;
    request.max_points = 6;
    request.threads = 1;
    return compute_modes(robot_, request);
  }

  std::filesystem::path model_file_;
  Robot robot_;
  test::KdlRobot kdl_;
  KDL::Chain chain_;
  std::optional<KdlLockedArm> arm_;
};

TEST_P(ShippedModel, EquilibriumAndLinearModesMatchAnEigenSolveOfKdlsDynamics) {
  const ModesResult result = modes();
  const Eigen::VectorXd q_eq = robot_.presets.at(0).q_eq_rad;
  const Eigen::VectorXd theta0 = q_eq + arm_->gravity(q_eq).cwiseQuotient(arm_->k_Nm_rad());
  EXPECT_LT((result.equilibrium.q_rad - q_eq).lpNorm<Eigen::Infinity>(), 1e-12);
  EXPECT_LT((result.equilibrium.theta_rad - theta0).lpNorm<Eigen::Infinity>(), 1e-12);

  const Eigen::MatrixXd G = arm_->gravity_jacobian(q_eq);
  const Eigen::MatrixXd stiffness = Eigen::MatrixXd(arm_->k_Nm_rad().asDiagonal()) + 0.5 * (G + G.transpose());
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(stiffness, arm_->mass_matrix(q_eq));
  ASSERT_EQ(solver.info(), Eigen::Success);
  ASSERT_EQ(result.linear_modes.size(), static_cast<std::size_t>(robot_.dof()));
  for (int i = 0; i < robot_.dof(); ++i) {
    ASSERT_GT(solver.eigenvalues()(i), 0.0) << "the equilibrium must be a strict minimum";
    const double frequency_hz = std::sqrt(solver.eigenvalues()(i)) / (2.0 * M_PI);
    EXPECT_NEAR(result.linear_modes[i].frequency_hz / frequency_hz, 1.0, 1e-8) << "mode " << i + 1;
  }
}

TEST_P(ShippedModel, BrakeOrbitReintegratedWithKdlReturnsToRest) {
  const ModesResult result = modes();
  ASSERT_EQ(result.generators.size(), 1u);
  ASSERT_GE(result.generators[0].points.size(), 6u) << result.generators[0].stop_detail;
  const GeneratorPoint& point = result.generators[0].points.back();
  ASSERT_GT(point.energy_J, 1e-2) << "a large enough orbit to be nonlinear";
  const Eigen::VectorXd theta0 = result.equilibrium.theta_rad;
  const int n = robot_.dof();
  Eigen::VectorXd start(2 * n);
  start << point.q_plus_rad, Eigen::VectorXd::Zero(n);
  // omega h = 2 pi / steps_per_period < 1e-3 for the period's own frequency.
  const int steps_per_half_period = 4000;
  const Eigen::VectorXd half = arm_->integrate(start, theta0, 0.5 * point.period_s, steps_per_half_period);
  const Eigen::VectorXd half_fine = arm_->integrate(start, theta0, 0.5 * point.period_s, 2 * steps_per_half_period);
  EXPECT_LT((half - half_fine).lpNorm<Eigen::Infinity>(), 1e-11) << "RK4's own error must be negligible";
  EXPECT_LT(half.tail(n).lpNorm<Eigen::Infinity>(), 1e-8) << "at rest after T/2";
  EXPECT_LT((half.head(n) - point.q_minus_rad).lpNorm<Eigen::Infinity>(), 1e-9) << "at q- after T/2";
  const Eigen::VectorXd whole = arm_->integrate(half, theta0, 0.5 * point.period_s, steps_per_half_period);
  EXPECT_LT(whole.tail(n).lpNorm<Eigen::Infinity>(), 1e-8) << "at rest after T";
  EXPECT_LT((whole.head(n) - point.q_plus_rad).lpNorm<Eigen::Infinity>(), 1e-9) << "back at q+ after T";
  // The orbit is not trivially at rest: it swings by more than the asserted bounds by far.
  EXPECT_GT((point.q_plus_rad - point.q_minus_rad).lpNorm<Eigen::Infinity>(), 1e-3);
}

INSTANTIATE_TEST_SUITE_P(Robots, ShippedModel, testing::Values("iiwa14/iiwa14.json", "panda/panda.json"),
                         [](const testing::TestParamInfo<std::string>& info) {
                           return info.param.substr(0, info.param.find('/'));
                         });

}  // namespace
}  // namespace nnm
