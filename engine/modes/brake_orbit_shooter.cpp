#include "engine/modes/brake_orbit_shooter.hpp"

#include <algorithm>
#include <numbers>

namespace nnm {

BrakeOrbitShooter::BrakeOrbitShooter(ConservativeSystem& system, const Eigen::VectorXd& q_ref_rad, double rtol,
                                     const std::atomic<bool>* cancel)
    : system_(system),
      q_ref_(q_ref_rad),
      rtol_(rtol),
      n_(system.dof()),
      jacobian_state_(Eigen::VectorXd::Zero(2 * system.dof())),
      q_work_(system.dof()),
      qdd_work_(system.dof()),
      dqdd_dq_(system.dof(), system.dof()),
      dqdd_dv_(system.dof(), system.dof()) {
  const int n = n_;
  // State y = (q - q_ref, v).
  auto rhs = [this, n](double, Cvode::ConstVectorRef y, Cvode::VectorRef ydot) {
    q_work_ = q_ref_ + y.head(n);
    ydot.head(n) = y.tail(n);
    ydot.tail(n) = system_.acceleration(q_work_, y.tail(n));
  };
  auto jacobian = [this, n](double, Cvode::ConstVectorRef y, Eigen::Ref<Eigen::MatrixXd> J) {
    update_jacobian(y);
    J.setZero();
    J.topRightCorner(n, n).setIdentity();
    J.bottomLeftCorner(n, n) = dqdd_dq_;
    J.bottomRightCorner(n, n) = dqdd_dv_;
  };
  CvodeOptions options;
  options.method = CvodeMethod::adams;
  options.rtol = rtol;
  cvode_ = std::make_unique<Cvode>(context_.get(), 2 * n, rhs, options, jacobian);
  if (cancel) cvode_->set_interrupt([cancel] { return cancel->load(std::memory_order_relaxed); });
  // S' = J S for S = dy/dy0: the variational equations.
  auto sensitivity_rhs = [this, n](double, Cvode::ConstVectorRef y, Cvode::ConstVectorRef,
                                   const Eigen::Ref<const Eigen::MatrixXd>& S, Eigen::Ref<Eigen::MatrixXd> Sdot) {
    update_jacobian(y);
    Sdot.topRows(n) = S.bottomRows(n);
    Sdot.bottomRows(n).noalias() = dqdd_dq_ * S.topRows(n);
    Sdot.bottomRows(n).noalias() += dqdd_dv_ * S.bottomRows(n);
  };
  // Sensitivities take part in the error test at a looser tolerance: without it their error reaches 1e-7 on strongly
  // nonlinear orbits, with it at 1e3 rtol (1e-8) the monodromy is good to ~1e-8 (the 1e-6 stability threshold needs
  // that) for ~10 % more work. Entries are O(1) (q directions) and O(1 / omega) (v directions): absolute = relative.
  sensitivity_options_.error_control = true;
  sensitivity_options_.rtol = 1e3 * rtol;
  sensitivity_options_.atol = Eigen::VectorXd::Constant(2 * n, 1e3 * rtol);
  cvode_->enable_sensitivities(sensitivity_rhs, Eigen::MatrixXd::Identity(2 * n, 2 * n), sensitivity_options_);
}

BrakeOrbitShooter::~BrakeOrbitShooter() = default;

void BrakeOrbitShooter::update_jacobian(const Eigen::Ref<const Eigen::VectorXd>& y) {
  if (jacobian_valid_ && y == jacobian_state_) return;
  jacobian_state_ = y;
  q_work_ = q_ref_ + y.head(n_);
  system_.acceleration_derivatives(q_work_, y.tail(n_), qdd_work_, dqdd_dq_, dqdd_dv_);
  jacobian_valid_ = true;
}

const BrakeOrbitShot& BrakeOrbitShooter::shoot(const Eigen::VectorXd& q0_rad, double tau_s, int sample_intervals,
                                               bool flow_jacobian) {
  const int n = n_;
  const int N = std::max(1, sample_intervals);
  // Absolute tolerances scaled to the amplitude A and to A omega for velocities (omega ~ pi / tau).
  const double amplitude = std::max((q0_rad - q_ref_).lpNorm<Eigen::Infinity>(), 1e-9);
  Eigen::VectorXd atol(2 * n);
  atol.head(n).setConstant(rtol_ * amplitude);
  atol.tail(n).setConstant(rtol_ * amplitude * std::numbers::pi / tau_s);
  cvode_->set_tolerances(rtol_, atol);
  Eigen::VectorXd y0 = Eigen::VectorXd::Zero(2 * n);
  y0.head(n) = q0_rad - q_ref_;
  jacobian_valid_ = false;
  cvode_->reset(0.0, y0);
  if (flow_jacobian) cvode_->reset_sensitivities(Eigen::MatrixXd::Identity(2 * n, 2 * n), sensitivity_options_);
  cvode_->set_stop_time(tau_s);

  shot_.t_s.resize(N + 1);
  shot_.q_rad.resize(n, N + 1);
  shot_.v_rad_s.resize(n, N + 1);
  shot_.t_s(0) = 0.0;
  shot_.q_rad.col(0) = q0_rad;
  shot_.v_rad_s.col(0).setZero();
  for (int j = 1; j <= N; ++j) {
    const double t = (j == N) ? tau_s : tau_s * j / N;
    cvode_->advance_to(t);
    shot_.t_s(j) = t;
    shot_.q_rad.col(j) = q_ref_ + cvode_->state().head(n);
    shot_.v_rad_s.col(j) = cvode_->state().tail(n);
  }
  shot_.q_end_rad = shot_.q_rad.col(N);
  shot_.v_end_rad_s = shot_.v_rad_s.col(N);
  shot_.a_end_rad_s2 = system_.acceleration(shot_.q_end_rad, shot_.v_end_rad_s);
  if (flow_jacobian) {
    shot_.flow_jacobian.resize(2 * n, 2 * n);
    cvode_->sensitivities(shot_.flow_jacobian);
  } else {
    shot_.flow_jacobian.resize(0, 0);
  }
  return shot_;
}

}  // namespace nnm
