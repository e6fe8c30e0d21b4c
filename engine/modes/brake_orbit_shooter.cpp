#include "engine/modes/brake_orbit_shooter.hpp"

#include <algorithm>
#include <numbers>
#include <stdexcept>

namespace nnm {

namespace {

// A coarse shot's rtol against the fine one's (1e-9 at the default 1e-12: 2.4 times fewer steps at order 8).
constexpr double kCoarseRtolFactor = 1e3;
// The monodromy's tolerances against rtol: the Magnus steps' local error (the fourth-order exponent's, while the step
// keeps the sixth-order one), and A's Chebyshev series (its error is the same at every step). Measured on candidate 1's
// 42 points and the iiwa's 49 (test_modes_multipliers): the multipliers within 5.2e-10 and 6.6e-11 of DOP853's
// variational columns at 1e-12 (at 1e4 instead of 1e5: 3.2e-11 and 7.2e-11, on 1.6 times the Magnus steps); the
// stability threshold (1e-6) and the branch test's phases need ~1e-8.
constexpr double kMonodromyTolFactor = 1e5, kSeriesTolFactor = 1e3;

int flow_jacobian_columns(ShotSensitivities sensitivities, int n) {
  switch (sensitivities) {
    case ShotSensitivities::none: return 0;
    case ShotSensitivities::position: return n;
    case ShotSensitivities::full: return 2 * n;
  }
  return 0;
}

}  // namespace

BrakeOrbitShooter::BrakeOrbitShooter(ConservativeSystem& system, const Eigen::VectorXd& q_ref_rad, double rtol,
                                     const std::atomic<bool>* cancel)
    : system_(system),
      q_ref_(q_ref_rad),
      rtol_(rtol),
      n_(system.dof()),
      plain_(make_integrator(1, cancel)),
      position_(make_integrator(1 + n_, cancel)),
      magnus_(
          n_,
          [this](const std::array<double, 3>& t_s, Eigen::MatrixXd& J) { acceleration_jacobian_.evaluate(t_s, J); },
          cancel),
      q_work_(n_),
      qdd_work_(n_),
      y_work_(2 * n_),
      dqdd_dq_(n_, n_),
      dqdd_dv_(n_, n_) {}

BrakeOrbitShooter::~BrakeOrbitShooter() = default;

DormandPrince853 BrakeOrbitShooter::make_integrator(int columns, const std::atomic<bool>* cancel) {
  return DormandPrince853(
      2 * n_, columns, [this](const Eigen::MatrixXd& Y, Eigen::MatrixXd& Ydot) { variational_rhs(Y, Ydot); },
      [this](const Eigen::VectorXd& y, Eigen::VectorXd& ydot) { state_rhs(y, ydot); }, cancel);
}

// y = (q - q_ref, v).
void BrakeOrbitShooter::state_rhs(const Eigen::VectorXd& y, Eigen::VectorXd& ydot) {
  q_work_ = q_ref_ + y.head(n_);
  ydot.head(n_) = y.tail(n_);
  ydot.tail(n_) = system_.acceleration(q_work_, y.tail(n_));
}

// Y = [y, S] with S' = J(y) S for S = dy/dy0 (or some of its columns): the variational equations.
void BrakeOrbitShooter::variational_rhs(const Eigen::MatrixXd& Y, Eigen::MatrixXd& Ydot) {
  const int n = n_;
  const auto y = Y.col(0);
  q_work_ = q_ref_ + y.head(n);
  Ydot.col(0).head(n) = y.tail(n);
  if (Y.cols() == 1) {
    Ydot.col(0).tail(n) = system_.acceleration(q_work_, y.tail(n));
    return;
  }
  system_.acceleration_derivatives(q_work_, y.tail(n), qdd_work_, dqdd_dq_, dqdd_dv_);
  Ydot.col(0).tail(n) = qdd_work_;
  const auto S = Y.rightCols(Y.cols() - 1);
  auto Sdot = Ydot.rightCols(Y.cols() - 1);
  Sdot.topRows(n) = S.bottomRows(n);
  Sdot.bottomRows(n).noalias() = dqdd_dq_ * S.topRows(n);
  Sdot.bottomRows(n).noalias() += dqdd_dv_ * S.bottomRows(n);
}

// [dq''/dq, dq''/dv] (n x 2n) at the full shot's orbit at t.
void BrakeOrbitShooter::acceleration_jacobian(double t_s, Eigen::MatrixXd& jacobian) {
  const int n = n_;
  trajectory_.state(t_s, y_work_);
  q_work_ = q_ref_ + y_work_.head(n);
  system_.acceleration_derivatives(q_work_, y_work_.tail(n), qdd_work_, dqdd_dq_, dqdd_dv_);
  jacobian.resize(n, 2 * n);
  jacobian << dqdd_dq_, dqdd_dv_;
}

DormandPrince853& BrakeOrbitShooter::integrator(ShotSensitivities sensitivities) {
  switch (sensitivities) {
    case ShotSensitivities::none: return plain_;
    case ShotSensitivities::position: return position_;
    case ShotSensitivities::full: return plain_;
  }
  return plain_;
}

const BrakeOrbitShot& BrakeOrbitShooter::shoot(const Eigen::VectorXd& q0_rad, double tau_s, int sample_intervals,
                                               ShotSensitivities sensitivities, ShotAccuracy accuracy) {
  const int n = n_;
  const int N = std::max(1, sample_intervals);
  const int columns = flow_jacobian_columns(sensitivities, n);
  if (sensitivities == ShotSensitivities::full && accuracy == ShotAccuracy::coarse)
    throw std::invalid_argument("BrakeOrbitShooter::shoot: the monodromy is never coarse");
  // Absolute tolerances scaled to the amplitude A and to A omega for velocities (omega ~ pi / tau).
  DormandPrinceTolerances tolerances;
  const double rtol = accuracy == ShotAccuracy::fine ? rtol_ : kCoarseRtolFactor * rtol_;
  tolerances.rtol = rtol;
  const double amplitude = std::max((q0_rad - q_ref_).lpNorm<Eigen::Infinity>(), 1e-9);
  tolerances.atol.resize(2 * n);
  tolerances.atol.head(n).setConstant(rtol * amplitude);
  tolerances.atol.tail(n).setConstant(rtol * amplitude * std::numbers::pi / tau_s);
  const bool full = sensitivities == ShotSensitivities::full;
  const int integrated_columns = full ? 0 : columns;  // the monodromy comes after the orbit
  Y0_.setZero(2 * n, 1 + integrated_columns);
  Y0_.col(0).head(n) = q0_rad - q_ref_;
  Y0_.rightCols(integrated_columns).setIdentity();
  output_times_s_.resize(N);
  for (int j = 1; j <= N; ++j) output_times_s_(j - 1) = (j == N) ? tau_s : tau_s * j / N;
  DormandPrince853& integrator = this->integrator(sensitivities);
  integrator.integrate(Y0_, tau_s, tolerances, output_times_s_, outputs_, full ? &trajectory_ : nullptr);

  shot_.t_s.resize(N + 1);
  shot_.q_rad.resize(n, N + 1);
  shot_.v_rad_s.resize(n, N + 1);
  shot_.t_s(0) = 0.0;
  shot_.t_s.tail(N) = output_times_s_;
  shot_.q_rad.col(0) = q0_rad;
  shot_.v_rad_s.col(0).setZero();
  shot_.q_rad.rightCols(N) = outputs_.topRows(n).colwise() + q_ref_;
  shot_.v_rad_s.rightCols(N) = outputs_.bottomRows(n);
  shot_.q_end_rad = shot_.q_rad.col(N);
  shot_.v_end_rad_s = shot_.v_rad_s.col(N);
  shot_.a_end_rad_s2 = system_.acceleration(shot_.q_end_rad, shot_.v_end_rad_s);
  shot_.steps = integrator.steps();
  shot_.flow_jacobian.resize(columns > 0 ? 2 * n : 0, columns);
  shot_.monodromy_steps = 0;
  if (full) {
    // A along the orbit as a Chebyshev series, which a Magnus node evaluates at a fraction of the cost of the
    // dynamics' derivatives; the orbit's mean step is the first one tried.
    acceleration_jacobian_.fit(
        tau_s, [this](double t_s, Eigen::MatrixXd& jacobian) { acceleration_jacobian(t_s, jacobian); },
        kSeriesTolFactor * rtol_, n);
    const double first_step_s = tau_s / static_cast<double>(shot_.steps);
    shot_.flow_jacobian = magnus_.fundamental_matrix(tau_s, first_step_s, kMonodromyTolFactor * rtol_);
    shot_.monodromy_steps = magnus_.steps();
  } else if (columns > 0) {
    shot_.flow_jacobian = integrator.state().rightCols(columns);
  }
  return shot_;
}

}  // namespace nnm
