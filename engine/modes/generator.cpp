#include "engine/modes/generator.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <utility>

#include "engine/common/angles.hpp"
#include "engine/modes/brake_orbit_shooter.hpp"
#include "engine/modes/branch_switch.hpp"
#include "engine/modes/floquet.hpp"

namespace nnm {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Newton's shots are coarse while the residual they should show is above this many times its tolerance: the coarse
// shots' integration error (rtol 1e-9) is then far below it (candidate 1: 12 % fewer instructions, periods within 4e-10).
constexpr double kCoarseShotsAbove = 1e3;

// Where a correction ends: with one more shot that gives the monodromy (every point kept); at the first coarse shot
// within kCoarseShotsAbove times the tolerance (the trials of an event landing, which need only the orbit's events: a
// residual of 5e-7 rad/s moves them by ~1e-8, far inside the landing windows); or at the first converged fine shot (the
// trials of a closure landing: there the branch of doubled orbits, q+ = q- on all of them, crosses the generator, and
// coarse shots' errors, amplified by the nearly singular corrector, carried a trial of the soft set-up onto it).
enum class CorrectionEnd { with_monodromy, near_convergence, at_convergence };

// A converged brake orbit in the continuation unknowns zeta = (q0 - q_eq, omega_k tau).
struct Corrected {
  Eigen::VectorXd zeta;
  BrakeOrbitShot shot;
  Eigen::MatrixXd jacobian;   // dr/dzeta, n x (n + 1)
  int shots = 0;
};

// How far an orbit is past each event (<= 0: not past it).
struct EventValues {
  double energy = -kInf;      // (E - E_max) / E_max
  double joint = -kInf;       // worst joint-limit excess [rad]
  double deflection = -kInf;  // worst deflection-bound excess [rad]
  double closure = -1.0;      // -(d . d_0) / |d_0|^2 of the stroke d = q+ - q- against the last point's d_0
  int joint_index = -1, deflection_index = -1;
};

enum class Event { energy, joint, deflection, closure };

// The closure value of p against the last point (-1 at the last point itself, 0 where q+ meets q-, > 0 past it; its
// strokes d_0 and d point opposite ways there). Only a stroke that passes through zero counts, not one that turns
// round: its chord from d_0 to d comes within a quarter of the larger stroke of zero.
double closure_value(const GeneratorPoint& last, const GeneratorPoint& p) {
  const Eigen::VectorXd d0 = last.q_plus_rad - last.q_minus_rad, d = p.q_plus_rad - p.q_minus_rad;
  const double g = -d.dot(d0) / d0.squaredNorm();
  if (!(g > 0.0)) return g;
  const Eigen::VectorXd chord = d - d0;
  const double nearest = -d0.dot(chord) / chord.squaredNorm();  // in (0, 1) when d . d0 < 0
  return (d0 + nearest * chord).norm() < 0.25 * std::max(d0.norm(), d.norm()) ? g : -1.0;
}

// [J; row^T], the (n + 1) x (n + 1) system of the tangent, the branch test and the corrector's step.
Eigen::MatrixXd bordered(const Eigen::MatrixXd& jacobian, const Eigen::VectorXd& row) {
  Eigen::MatrixXd augmented(jacobian.rows() + 1, jacobian.cols());
  augmented.topRows(jacobian.rows()) = jacobian;
  augmented.bottomRows(1) = row.transpose();
  return augmented;
}

// A converged orbit as a generator point, with its event values.
struct Candidate {
  GeneratorPoint point;
  EventValues events;
};

class GeneratorTracer {
 public:
  GeneratorTracer(ConservativeSystem& system, const GeneratorSetup& setup,
                  const std::function<void(const GeneratorPoint&)>& on_point, const std::atomic<bool>* cancel)
      : system_(system),
        setup_(setup),
        options_(setup.options),
        on_point_(on_point),
        cancel_(cancel),
        n_(system.dof()),
        omega_(setup.mode.omega_rad_s),
        shooter_(system, setup.q_eq_rad, setup.options.rtol, cancel) {}

  GeneratorResult run();

 private:
  // The branch at the last accepted point: where it is, where it goes, and the sign of each branch-point test there.
  struct BranchState {
    Eigen::VectorXd zeta, tangent;
    Eigen::MatrixXd jacobian;
    double determinant_test = 0.0;   // det [J; t^T]
    double floquet_test = 0.0;       // floquet_branch_test of its multipliers
    EventValues events;
  };

  bool cancelled() const { return cancel_ && cancel_->load(std::memory_order_relaxed); }
  // Second-order predictor along the branch: tangent plus the curvature seen over the last step.
  Eigen::VectorXd predict(const Eigen::VectorXd& zeta, const Eigen::VectorXd& t, double step) const {
    return curvature_.size() == zeta.size() ? Eigen::VectorXd(zeta + step * t + 0.5 * step * step * curvature_)
                                            : Eigen::VectorXd(zeta + step * t);
  }
  std::optional<Corrected> correct(const Eigen::VectorXd& zeta_predicted, const Eigen::VectorXd& tangent,
                                   const Eigen::MatrixXd& jacobian_guess,
                                   CorrectionEnd end = CorrectionEnd::with_monodromy,
                                   ShotAccuracy first_shot = ShotAccuracy::coarse);
  Eigen::VectorXd tangent(const Eigen::MatrixXd& jacobian, const Eigen::VectorXd& previous) const;
  double branch_test(const Eigen::MatrixXd& jacobian, const Eigen::VectorXd& t) const;
  Candidate make_candidate(const Corrected& c);
  std::string joint_name(int i) const;
  void accept(GeneratorPoint point);
  void stop(StopReason reason, std::string detail);
  bool start();
  bool may_step(double h);
  double step(double h);
  bool jumped(const Corrected& c, const Eigen::VectorXd& predicted, const Eigen::VectorXd& t_new) const;
  std::optional<Event> first_event_crossed(const EventValues& reached) const;
  bool finish_at_event(Event event, double h, Candidate beyond);
  // What follows a point: the same branch, the end, or the switch to the branch bifurcating before it.
  enum class AfterPoint { go_on, stop, switch_branch };
  AfterPoint flag_branch_point(GeneratorPoint& p, double determinant_test, double floquet_test);
  void switch_to_bifurcating_branch(const BranchState& before);
  bool starts_past_an_event(const EventValues& ev);
  double next_step(double h, const Corrected& c, const Eigen::VectorXd& predicted) const;
  // Lands on the first event crossed between the current point (step 0) and step h: the final candidate, or nullopt.
  std::optional<Candidate> land_on_event(Event event, double h, Candidate beyond);
  // d(sqrt(E / E_max)) / d step at a converged station of an energy landing, whose energy value is g.
  double energy_amplitude_slope(const Corrected& c, double step, double g) const;
  static double value_of(Event event, const EventValues& v) {
    switch (event) {
      case Event::energy: return v.energy;
      case Event::joint: return v.joint;
      case Event::deflection: return v.deflection;
      case Event::closure: return v.closure;
    }
    return kInf;
  }
  void stop_for(Event event, const GeneratorPoint& p, const EventValues& v);

  ConservativeSystem& system_;
  const GeneratorSetup& setup_;
  const ContinuationOptions& options_;
  const std::function<void(const GeneratorPoint&)>& on_point_;
  const std::atomic<bool>* cancel_;
  int n_;
  double omega_;
  BrakeOrbitShooter shooter_;
  BranchState branch_;
  Eigen::VectorXd curvature_;  // dt/ds, empty until two points exist
  bool done_ = false;          // a stop reason is set
  bool switched_ = false;      // on the bifurcating branch of the first branch point
  GeneratorResult result_;
};

std::optional<Corrected> GeneratorTracer::correct(const Eigen::VectorXd& zeta_predicted, const Eigen::VectorXd& t,
                                                  const Eigen::MatrixXd& jacobian_guess, CorrectionEnd end,
                                                  ShotAccuracy first_shot) {
  // Newton on [r(zeta); t^T (zeta - zeta_predicted)] = 0. With a guess (the last point's Jacobian) the iterations are
  // chord steps on plain shots; position sensitivities (cheap: outside the error test) give dr/dq0 without a guess or
  // when chord steps are slow. Once converged, or expected to be, one full shot gives the monodromy and the exact
  // Jacobian at that zeta; it must be converged itself, so the point returned always carries both.
  const int n = n_;
  // The point's samples come from its last shot: the full one, or at convergence any shot. The others end at tau
  // only (the dense output does not change the steps, so this changes no number).
  const int intervals = 2 * (setup_.orbit_samples - 1);
  Corrected c;
  c.zeta = zeta_predicted;
  c.jacobian = jacobian_guess.size() > 0 ? jacobian_guess : Eigen::MatrixXd::Zero(n, n + 1);
  ShotSensitivities next = jacobian_guess.size() > 0 ? ShotSensitivities::none : ShotSensitivities::position;
  ShotAccuracy accuracy = first_shot;  // coarse for a prediction, whose residual is far above the tolerance
  double previous_residual = kInf;
  Eigen::VectorXd step, previous_r;  // the last Newton step and the residual before it
  for (int iteration = 0; iteration < options_.max_newton_iterations + 2; ++iteration) {
    if (cancelled()) return std::nullopt;
    const double tau = c.zeta(n) / omega_;
    if (!(tau > 0.0) || !c.zeta.allFinite()) return std::nullopt;
    const ShotSensitivities kind = next;
    try {
      const bool kept = kind == ShotSensitivities::full || end != CorrectionEnd::with_monodromy;
      c.shot = shooter_.shoot(setup_.q_eq_rad + c.zeta.head(n), tau, kept ? intervals : 1, kind, accuracy);
    } catch (const IntegrationError&) {
      return std::nullopt;  // the caller halves the step
    }
    ++c.shots;
    const bool exact = kind != ShotSensitivities::none;
    if (exact) {
      c.jacobian.leftCols(n) = c.shot.flow_jacobian.bottomLeftCorner(n, n);
    } else if (step.size() > 0) {
      // Broyden: the chord Jacobian learns the secant r(zeta) - r(zeta - step) (superlinear instead of linear).
      c.jacobian += (c.shot.v_end_rad_s - previous_r - c.jacobian * step) * step.transpose() / step.squaredNorm();
    }
    c.jacobian.col(n) = c.shot.a_end_rad_s2 / omega_;  // dr/dtau is exact on every shot
    const double residual = c.shot.v_end_rad_s.lpNorm<Eigen::Infinity>();
    if (end == CorrectionEnd::near_convergence && residual < kCoarseShotsAbove * options_.residual_tol_rad_s) return c;
    if (residual < options_.residual_tol_rad_s) {
      const bool ends = kind == ShotSensitivities::full || end == CorrectionEnd::at_convergence;
      if (ends && accuracy == ShotAccuracy::fine) return c;
      // Same zeta again, at the fine tolerance (and with the monodromy when asked for).
      next = end == CorrectionEnd::with_monodromy ? ShotSensitivities::full : ShotSensitivities::none;
      accuracy = ShotAccuracy::fine;
      continue;
    }
    const double rate = residual / previous_residual;  // 0 on the first shot
    if (rate > 2.0 || (exact && iteration >= options_.max_newton_iterations)) return std::nullopt;  // diverging
    // Chord steps converge linearly (assume a rate of 0.1 until measured): position sensitivities when they are slow
    // (not twice in a row: an exact shot's rate is the chord step's before it), the full shot at once when the next
    // residual will be well below the tolerance. A full shot not converged (its error test takes other steps, so its
    // residual differs by the integration error) is followed by full Newton.
    const double expected_rate = iteration == 0 ? 0.1 : rate;
    const bool monodromy_next =
        end == CorrectionEnd::with_monodromy &&
        (kind == ShotSensitivities::full || expected_rate * residual < 0.1 * options_.residual_tol_rad_s);
    next = monodromy_next           ? ShotSensitivities::full
           : rate > 0.5 && !exact ? ShotSensitivities::position
                                  : ShotSensitivities::none;
    const bool far = expected_rate * residual > kCoarseShotsAbove * options_.residual_tol_rad_s;
    accuracy = next != ShotSensitivities::full && (far || end == CorrectionEnd::near_convergence) ? ShotAccuracy::coarse
                                                                                                 : ShotAccuracy::fine;
    previous_residual = residual;
    Eigen::VectorXd rhs(n + 1);
    rhs.head(n) = -c.shot.v_end_rad_s;
    rhs(n) = -t.dot(c.zeta - zeta_predicted);
    step = bordered(c.jacobian, t).partialPivLu().solve(rhs);
    previous_r = c.shot.v_end_rad_s;
    c.zeta += step;
  }
  return std::nullopt;
}

Eigen::VectorXd GeneratorTracer::tangent(const Eigen::MatrixXd& jacobian, const Eigen::VectorXd& previous) const {
  // Null vector of J with t_prev^T t = 1, so the sign follows the branch.
  Eigen::VectorXd e = Eigen::VectorXd::Zero(n_ + 1);
  e(n_) = 1.0;
  return bordered(jacobian, previous).partialPivLu().solve(e).normalized();
}

double GeneratorTracer::branch_test(const Eigen::MatrixXd& jacobian, const Eigen::VectorXd& t) const {
  // det [J; t^T] changes sign at a simple branch point, not at a fold.
  return bordered(jacobian, t).partialPivLu().determinant();
}

Candidate GeneratorTracer::make_candidate(const Corrected& c) {
  const int n = n_;
  const BrakeOrbitShot& shot = c.shot;
  const int samples = static_cast<int>(shot.t_s.size());  // 2 (orbit_samples - 1) + 1
  Candidate candidate;
  GeneratorPoint& p = candidate.point;
  EventValues& ev = candidate.events;
  p.q_plus_rad = shot.q_rad.col(0);
  p.q_minus_rad = shot.q_end_rad;
  const double tau = c.zeta(n) / omega_;
  p.period_s = 2.0 * tau;
  p.frequency_hz = 1.0 / p.period_s;
  const double V0 = system_.potential(p.q_plus_rad);
  p.energy_J = V0 - setup_.potential_eq_J;
  p.residual_rad_s = shot.v_end_rad_s.lpNorm<Eigen::Infinity>();
  if (shot.flow_jacobian.cols() == 2 * n) {  // an event landing's trials have none
    p.floquet = brake_orbit_floquet_multipliers(shot.flow_jacobian);
    p.stable = floquet_stable(p.floquet);
  }
  p.switched_branch = switched_;
  ev.energy = (p.energy_J - setup_.max_energy_J) / setup_.max_energy_J;
  if (!result_.points.empty()) ev.closure = closure_value(result_.points.back(), p);

  // Along the orbit (all samples): energy drift, deflections, limits.
  const OrbitBounds& b = setup_.bounds;
  const bool has_limits = b.q_lower_rad.size() == n, has_deflection = b.theta0_rad.size() == n;
  p.max_deflection_rad = Eigen::VectorXd::Zero(has_deflection ? n : 0);
  for (int j = 0; j < samples; ++j) {
    const auto q = shot.q_rad.col(j);
    const double E = system_.energy(q, shot.v_rad_s.col(j)) - V0;  // relative to E(0) = V(q+)
    p.energy_drift = std::max(p.energy_drift, std::abs(E) / std::max(p.energy_J, 1e-300));
    for (int i = 0; i < n; ++i) {
      if (has_limits) {
        const double excess = std::max(q(i) - b.q_upper_rad(i), b.q_lower_rad(i) - q(i));
        if (excess > ev.joint) ev.joint = excess, ev.joint_index = i;
      }
      if (has_deflection) {
        const double phi = b.theta0_rad(i) - q(i);
        p.max_deflection_rad(i) = std::max(p.max_deflection_rad(i), std::abs(phi));
        const double excess = std::max(phi - b.phi_upper_rad(i), b.phi_lower_rad(i) - phi);
        if (excess > ev.deflection) ev.deflection = excess, ev.deflection_index = i;
      }
    }
  }
  p.within_limits = !(ev.joint > 0.0);
  p.within_deflection_bounds = !(ev.deflection > 0.0);

  // Kept samples: every other one; the fit uses them and its error is measured on the others.
  const int kept = setup_.orbit_samples;
  p.orbit.t_s.resize(kept);
  p.orbit.q_rad.resize(n, kept);
  p.orbit.qd_rad_s.resize(n, kept);
  for (int j = 0; j < kept; ++j) {
    p.orbit.t_s(j) = shot.t_s(2 * j);
    p.orbit.q_rad.col(j) = shot.q_rad.col(2 * j);
    p.orbit.qd_rad_s.col(j) = shot.v_rad_s.col(2 * j);
  }
  if (system_.tcp_position(p.q_plus_rad)) {
    p.orbit.p_WTcp_m.resize(3, kept);
    for (int j = 0; j < kept; ++j) p.orbit.p_WTcp_m.col(j) = *system_.tcp_position(p.orbit.q_rad.col(j));
  } else {
    p.orbit.p_WTcp_m.resize(3, 0);
  }
  p.fourier = fit_brake_orbit_reference(p.period_s, p.orbit.q_rad, kept - 2);
  for (int j = 1; j < samples; j += 2)
    p.fourier_fit_error_rad = std::max(
        p.fourier_fit_error_rad, (p.fourier.derivative(shot.t_s(j), 0) - shot.q_rad.col(j)).lpNorm<Eigen::Infinity>());
  return candidate;
}

std::string GeneratorTracer::joint_name(int i) const {
  if (i >= 0 && i < static_cast<int>(setup_.bounds.joint_names.size())) return "'" + setup_.bounds.joint_names[i] + "'";
  return std::to_string(i);
}

void GeneratorTracer::accept(GeneratorPoint point) {
  result_.points.push_back(std::move(point));
  if (on_point_) on_point_(result_.points.back());
}

void GeneratorTracer::stop_for(Event event, const GeneratorPoint& p, const EventValues& v) {
  std::ostringstream detail;
  detail.precision(4);
  switch (event) {
    case Event::energy:
      result_.stop_reason = StopReason::energy_limit;
      detail << "energy limit " << setup_.max_energy_J << " J reached";
      break;
    case Event::joint:
      result_.stop_reason = StopReason::joint_limit;
      detail << "joint " << joint_name(v.joint_index) << " crosses its limit at E = " << p.energy_J << " J";
      break;
    case Event::deflection: {
      result_.stop_reason = StopReason::deflection_bound;
      const int i = v.deflection_index;
      detail << "deflection of joint " << joint_name(i) << " crosses its bound "
             << std::max(-setup_.bounds.phi_lower_rad(i), setup_.bounds.phi_upper_rad(i)) * kDegPerRad
             << " deg at E = " << p.energy_J << " J";
      break;
    }
    case Event::closure: {
      result_.stop_reason = StopReason::closed_curve;
      double highest_J = p.energy_J;
      for (const GeneratorPoint& q : result_.points) highest_J = std::max(highest_J, q.energy_J);
      detail << "q+ meets q- at E = " << p.energy_J << " J (an orbit back at rest where it started, a brake orbit of "
             << "half the period traced twice): the generator is a closed curve whose orbits go up to " << highest_J
             << " J; beyond, the continuation retraces them with q+ and q- swapped";
      break;
    }
  }
  result_.stop_detail = detail.str();
}

std::optional<Candidate> GeneratorTracer::land_on_event(Event event, double h, Candidate beyond) {
  // Regula falsi (Illinois) on g(step) between the current point (g < 0) and the crossing step (g > 0). The energy
  // limit keeps the last point at or below it (g in (-tol, 0]), limits, bounds and the closure keep the first point
  // beyond them (g in (0, tol)). It aims at the middle of that window, so the first shot inside it ends the search
  // instead of a one-sided approach to g = 0 (the presets' eight landings took 30 shots, now 17). The energy, whose
  // slope along the hyperplanes the station's Jacobian gives, takes Newton steps instead once a trial converged: the
  // iiwa's slowest generator landed on 2 J in two trials instead of four (regula falsi crept up from one side).
  const double tolerance = event == Event::energy ? 1e-3 : 1e-4;
  const auto landed = [&](double g) {
    return event == Event::energy ? g <= 0.0 && g > -tolerance : g > 0.0 && g < tolerance;
  };
  if (landed(value_of(event, beyond.events))) return beyond;
  // The secant works on sqrt(E / E_max) - 1 for the energy: the amplitude, nearly linear in the step, where E is not.
  const auto linear = [event](double g) { return event == Event::energy ? std::sqrt(std::max(1.0 + g, 0.0)) - 1.0 : g; };
  const double aim = linear(event == Event::energy ? -0.5 * tolerance : 0.5 * tolerance);
  double lo = 0.0, f_lo = linear(value_of(event, branch_.events)) - aim, hi = h;
  double f_hi = linear(value_of(event, beyond.events)) - aim;
  bool hi_known = true;  // false after a failed correction at hi: bisect until a shot there succeeds
  int last_side = 0;     // +1: the last shot replaced hi, -1: lo; twice on one side halves the other end's value
  Eigen::MatrixXd guess = branch_.jacobian;  // then the last trial's: nearer than the current point's
  // The last converged trial's correction (zeta - prediction) starts the next: it changes slowly with the step, so the
  // next trial begins ~1e-5 rad/s off instead of the prediction's ~6e-4 (measured on the iiwa's generator 1).
  Eigen::VectorXd correction = Eigen::VectorXd::Zero(n_ + 1);
  // The energy's Newton step from the last trial; NaN for none (a std::optional here trips GCC 12's
  // -Wmaybe-uninitialized in the -O1 sanitizer builds).
  double newton_step = std::numeric_limits<double>::quiet_NaN();
  const CorrectionEnd trial_end =
      event == Event::closure ? CorrectionEnd::at_convergence : CorrectionEnd::near_convergence;
  for (int iteration = 0; iteration < 10; ++iteration) {
    double step = !std::isnan(newton_step) ? newton_step
                  : hi_known               ? lo + (hi - lo) * f_lo / (f_lo - f_hi)
                                           : 0.5 * (lo + hi);
    if (!(step > lo && step < hi)) step = 0.5 * (lo + hi);  // also a Newton step outside the bracket
    // The trials need the orbit only (to a coarse residual but for the closure): the monodromy's shot (on a slow orbit
    // it resolves the fastest mode) and the fine tolerance wait for the one that lands.
    const Eigen::VectorXd predicted = predict(branch_.zeta, branch_.tangent, step);
    const std::optional<Corrected> c = correct(predicted + correction, branch_.tangent, guess, trial_end);
    newton_step = std::numeric_limits<double>::quiet_NaN();
    if (!c) {
      if (cancelled()) return std::nullopt;
      hi = step, hi_known = false;  // treat a failed correction like a crossing: search closer to the current point
      continue;
    }
    guess = c->jacobian;
    correction = c->zeta - predicted;
    const double g = value_of(event, make_candidate(*c).events);
    if (landed(g)) {
      // The same station to the fine tolerance, now with the monodromy: within 1e3 times the tolerance already, so
      // fine from the first shot.
      const std::optional<Corrected> full =
          correct(c->zeta, branch_.tangent, c->jacobian, CorrectionEnd::with_monodromy, ShotAccuracy::fine);
      if (!full) return std::nullopt;
      return make_candidate(*full);
    }
    if (linear(g) > aim) {
      hi = step, f_hi = linear(g) - aim, hi_known = true;
      if (last_side == 1) f_lo *= 0.5;
      last_side = 1;
    } else {
      lo = step, f_lo = linear(g) - aim;
      if (last_side == -1) f_hi *= 0.5;
      last_side = -1;
    }
    if (event == Event::energy) {
      const double slope = energy_amplitude_slope(*c, step, g);
      if (slope > 0.0) newton_step = step + (aim - linear(g)) / slope;
    }
  }
  return std::nullopt;  // not landed (a long step, corrections failing near the event): the caller shortens the step
}

// The station moves along dz with [J; t^T] dz = [0; t^T prediction'(step)] (J dz = 0 keeps the residual zero, the last
// row follows the hyperplane), and E = V(q+) - V_eq = E_max (1 + g) changes by grad V . dz_q.
double GeneratorTracer::energy_amplitude_slope(const Corrected& c, double step, double g) const {
  const int n = n_;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + 1);
  rhs(n) = 1.0 + (curvature_.size() == n + 1 ? step * branch_.tangent.dot(curvature_) : 0.0);
  const Eigen::VectorXd dq = bordered(c.jacobian, branch_.tangent).partialPivLu().solve(rhs).head(n);
  const double dE = system_.potential_gradient(setup_.q_eq_rad + c.zeta.head(n)).dot(dq);
  return g > -1.0 ? 0.5 * dE / (setup_.max_energy_J * std::sqrt(1.0 + g)) : 0.0;
}

void GeneratorTracer::stop(StopReason reason, std::string detail) {
  result_.stop_reason = reason;
  result_.stop_detail = std::move(detail);
  done_ = true;
}

// The seed orbit near the linear mode (physics.md 2) as the first point: false when the generator ends there.
bool GeneratorTracer::start() {
  const int n = n_;
  const Eigen::VectorXd& v = setup_.mode.shape;
  // q0 = q_eq + s v_k with E = 1/2 s^2 omega^2 v^T M0 v = seed_energy (v is M0-normalized), below an energy limit
  // smaller than the seed's default, so that every point stays within the limit.
  const double seed_energy_J = std::min(options_.seed_energy_J, 0.5 * setup_.max_energy_J);
  const double s = std::sqrt(2.0 * seed_energy_J) / omega_;
  Eigen::VectorXd zeta(n + 1);
  zeta.head(n) = s * v;
  zeta(n) = std::numbers::pi;
  Eigen::VectorXd t = Eigen::VectorXd::Zero(n + 1);
  t.head(n) = v.normalized();
  const std::optional<Corrected> c = correct(zeta, t, Eigen::MatrixXd());
  if (!c) {
    if (cancelled()) stop(StopReason::cancelled, "cancelled");
    else stop(StopReason::min_step, "the seed orbit near the linear mode did not converge");
    return false;
  }
  branch_.zeta = c->zeta;
  branch_.jacobian = c->jacobian;
  branch_.tangent = tangent(c->jacobian, t);
  branch_.determinant_test = branch_test(c->jacobian, branch_.tangent);
  Candidate first = make_candidate(*c);
  branch_.floquet_test = floquet_branch_test(first.point.floquet);
  branch_.events = first.events;
  accept(std::move(first.point));
  return !starts_past_an_event(branch_.events);
}

// The first point of a branch (the seed, or the first after a switch) already past a limit ends the generator there.
bool GeneratorTracer::starts_past_an_event(const EventValues& ev) {
  if (!(ev.energy > 0.0 || ev.joint > 0.0 || ev.deflection > 0.0)) return false;
  stop_for(ev.joint > 0.0 ? Event::joint : ev.deflection > 0.0 ? Event::deflection : Event::energy,
           result_.points.back(), ev);
  done_ = true;
  return true;
}

// Whether another step of size h may be tried: not when stopped, out of points, cancelled or below the minimum step.
bool GeneratorTracer::may_step(double h) {
  if (done_) return false;
  if (static_cast<int>(result_.points.size()) >= setup_.max_points) {
    stop(StopReason::point_budget, "point budget of " + std::to_string(setup_.max_points) + " spent");
  } else if (cancelled()) {
    stop(StopReason::cancelled, "cancelled");
  } else if (h < options_.min_step_rad) {
    std::ostringstream detail;
    detail.precision(4);
    detail << "step below " << options_.min_step_rad << " rad at E = " << result_.points.back().energy_J << " J";
    stop(StopReason::min_step, detail.str());
  }
  return !done_;
}

// Branch-jump guard: the step must look like an arc of one curve (on a circular arc the new tangent is the old one
// mirrored about the chord; a corrector that lands on a crossing branch brings that branch's tangent instead, about a
// whole turn away from the mirror image, while a smooth arc stays within a third of its turn), the tangent may not
// turn back, the period and the far turning point may not jump. Turns under 2 deg count as 2: on a nearly straight
// stretch an inflection's S puts the mirror image a few tenths of a degree off.
bool GeneratorTracer::jumped(const Corrected& c, const Eigen::VectorXd& predicted, const Eigen::VectorXd& t_new) const {
  const int n = n_;
  const auto angle_deg = [](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    return std::acos(std::clamp(a.dot(b), -1.0, 1.0)) * kDegPerRad;
  };
  const double turn_deg = angle_deg(t_new, branch_.tangent);
  const Eigen::VectorXd chord = (c.zeta - branch_.zeta).normalized();
  const double arc_deviation_deg = angle_deg(t_new, 2.0 * chord.dot(branch_.tangent) * chord - branch_.tangent);
  const double period_jump = std::abs(c.zeta(n) - predicted(n)) / branch_.zeta(n);
  const double q_plus_change = (c.zeta.head(n) - branch_.zeta.head(n)).norm();
  const double q_minus_change = (c.shot.q_end_rad - result_.points.back().q_minus_rad).norm();
  return turn_deg > options_.max_turn_deg || arc_deviation_deg > options_.max_arc_deviation * std::max(turn_deg, 2.0) ||
         period_jump > options_.max_period_jump || q_minus_change > 5.0 * q_plus_change + 1e-9;
}

// The first event crossed along the step to an orbit with event values `reached`, by linear interpolation of each.
std::optional<Event> GeneratorTracer::first_event_crossed(const EventValues& reached) const {
  std::optional<Event> crossed;
  double first_fraction = kInf;
  for (Event e : {Event::energy, Event::joint, Event::deflection, Event::closure}) {
    const double g1 = value_of(e, reached), g0 = value_of(e, branch_.events);
    if (g1 > 0.0) {
      const double fraction = std::isfinite(g0) ? g0 / (g0 - g1) : 0.0;
      if (fraction < first_fraction) first_fraction = fraction, crossed = e;
    }
  }
  return crossed;
}

// Lands on the event and stops there; false when it did not land (the step is then retried shorter).
bool GeneratorTracer::finish_at_event(Event event, double h, Candidate beyond) {
  std::optional<Candidate> last = land_on_event(event, h, std::move(beyond));
  if (cancelled()) {
    stop(StopReason::cancelled, "cancelled");
    return true;
  }
  if (!last) return false;
  stop_for(event, last->point, last->events);
  accept(std::move(last->point));
  done_ = true;
  return true;
}

// Flags p when a branch-point test changed sign since the last point (a singular tangent system, or a multiplier
// pair through +1 to or from the positive real axis), and says what the options make of it. Only a singular tangent
// system has another branch of brake orbits to switch to; a multiplier pair alone is flagged and passed.
GeneratorTracer::AfterPoint GeneratorTracer::flag_branch_point(GeneratorPoint& p, double determinant_test,
                                                               double floquet_test) {
  const bool singular = (determinant_test > 0.0) != (branch_.determinant_test > 0.0);
  p.branch_point = singular || (floquet_test > 0.0) != (branch_.floquet_test > 0.0);
  if (!p.branch_point) return AfterPoint::go_on;
  switch (options_.at_branch_point) {
    case BranchPointAction::continue_through: return AfterPoint::go_on;
    case BranchPointAction::switch_branch:
      return singular && !switched_ ? AfterPoint::switch_branch : AfterPoint::go_on;
    case BranchPointAction::stop: {
      std::ostringstream detail;
      detail.precision(4);
      detail << "branch point between E = " << result_.points.back().energy_J << " J and " << p.energy_J << " J";
      stop(StopReason::branch_point, detail.str());
      return AfterPoint::stop;
    }
  }
  return AfterPoint::stop;
}

// From the branch point between `before` and the current point (where det [J; t^T] is zero by linear interpolation)
// along the bifurcating direction d: the first orbit on the hyperplane d^T (zeta - zeta_bp) = h, by exact Newton
// (the interpolated Jacobian is singular there), towards higher energy first, halving h when neither side converges.
void GeneratorTracer::switch_to_bifurcating_branch(const BranchState& before) {
  const int n = n_;
  const double w = before.determinant_test / (before.determinant_test - branch_.determinant_test);
  const Eigen::VectorXd zeta_bp = before.zeta + w * (branch_.zeta - before.zeta);
  const Eigen::MatrixXd jacobian_bp = before.jacobian + w * (branch_.jacobian - before.jacobian);
  const Eigen::VectorXd t_bp = (before.tangent + w * (branch_.tangent - before.tangent)).normalized();
  Eigen::VectorXd d = bifurcating_direction(jacobian_bp, t_bp);
  double h = (branch_.zeta - before.zeta).norm();
  const auto energy_at = [&](const Eigen::VectorXd& zeta) { return system_.potential(setup_.q_eq_rad + zeta.head(n)); };
  if (energy_at(zeta_bp - h * d) > energy_at(zeta_bp + h * d)) d = -d;
  for (int attempt = 0; attempt < 4 && !cancelled(); ++attempt, h *= 0.5) {
    for (const double side : {1.0, -1.0}) {
      const Eigen::VectorXd direction = side * d;
      const std::optional<Corrected> c = correct(zeta_bp + h * direction, direction, Eigen::MatrixXd());
      if (!c) continue;
      const Eigen::VectorXd t = tangent(c->jacobian, direction);
      switched_ = true;
      Candidate candidate = make_candidate(*c);
      branch_ = {c->zeta, t, c->jacobian, branch_test(c->jacobian, t), floquet_branch_test(candidate.point.floquet),
                 candidate.events};
      branch_.events.closure = -1.0;
      curvature_.resize(0);  // the old branch's curvature would bend the new branch's first prediction
      accept(std::move(candidate.point));
      starts_past_an_event(branch_.events);
      return;
    }
  }
  if (cancelled()) return stop(StopReason::cancelled, "cancelled");
  std::ostringstream detail;
  detail.precision(4);
  const std::size_t flagged = result_.points.size() - 1;  // the point past the branch point; one before it exists
  detail << "the branch bifurcating between E = " << result_.points[flagged - 1].energy_J << " J and "
         << result_.points[flagged].energy_J << " J could not be followed";
  stop(StopReason::branch_point, detail.str());
}

// Step control by the predictor's error e = |zeta - zeta_predicted| in the continuation variables: a predictor of
// order p errs as h^(p+1) (p = 2 with the curvature, 1 before), so h (target / e)^(1/(p+1)) puts the next error near
// the target. Points then lie densely where the curve bends and sparsely where it is straight, evenly along what the
// plots show instead of crowding at low energy. The corrector's iteration count does not shrink the step: 6 to 10
// shots are its normal work from a 1e-2 rad miss, and halving on them made the step see-saw (18 % more points on the
// presets).
double GeneratorTracer::next_step(double h, const Corrected& c, const Eigen::VectorXd& predicted) const {
  const double error = (c.zeta - predicted).norm();
  const double order = curvature_.size() > 0 ? 3.0 : 2.0;
  const double factor = error > 0.0 ? std::pow(options_.predictor_error_target_rad / error, 1.0 / order) : kInf;
  return h * std::clamp(factor, options_.min_step_factor, options_.max_step_factor);
}

// One continuation step of size h: a point accepted, or an event landed on; returns the next step size.
double GeneratorTracer::step(double h) {
  const Eigen::VectorXd predicted = predict(branch_.zeta, branch_.tangent, h);
  const std::optional<Corrected> c = correct(predicted, branch_.tangent, branch_.jacobian);
  if (!c) return options_.min_step_factor * h;
  const Eigen::VectorXd t_new = tangent(c->jacobian, branch_.tangent);
  if (jumped(*c, predicted, t_new)) return options_.min_step_factor * h;
  Candidate candidate = make_candidate(*c);
  if (const std::optional<Event> crossed = first_event_crossed(candidate.events))
    return finish_at_event(*crossed, h, std::move(candidate)) ? h : options_.min_step_factor * h;
  const double determinant_test = branch_test(c->jacobian, t_new);
  const double floquet_test = floquet_branch_test(candidate.point.floquet);
  const AfterPoint after = flag_branch_point(candidate.point, determinant_test, floquet_test);
  accept(std::move(candidate.point));
  if (after == AfterPoint::stop) return h;
  const double next = next_step(h, *c, predicted);
  curvature_ = (t_new - branch_.tangent) / (c->zeta - branch_.zeta).norm();
  const BranchState before = std::exchange(branch_, {c->zeta, t_new, c->jacobian, determinant_test, floquet_test,
                                                     candidate.events});
  branch_.events.closure = -1.0;  // the next strokes are measured against this point's
  if (after == AfterPoint::switch_branch) switch_to_bifurcating_branch(before);
  return next;
}

GeneratorResult GeneratorTracer::run() {
  result_.index = setup_.mode.index;
  if (!start()) return result_;
  const auto cap = [&](double h) {
    return std::min({h, options_.max_step_rad, options_.max_relative_step * branch_.zeta.head(n_).norm()});
  };
  for (double h = cap(options_.max_relative_step * branch_.zeta.head(n_).norm()); may_step(h);) h = cap(step(h));
  return result_;
}

}  // namespace

GeneratorResult trace_generator(ConservativeSystem& system, const GeneratorSetup& setup,
                                const std::function<void(const GeneratorPoint&)>& on_point,
                                const std::atomic<bool>* cancel) {
  GeneratorTracer tracer(system, setup, on_point, cancel);
  return tracer.run();
}

}  // namespace nnm
