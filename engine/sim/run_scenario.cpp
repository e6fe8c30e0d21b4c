#include "engine/sim/run_scenario.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <optional>
#include <sstream>

#include "engine/common/errors.hpp"
#include "engine/metrics/metric_window_warnings.hpp"
#include "engine/metrics/simulation_metrics.hpp"
#include "engine/ode/bdf_integrator.hpp"
#include "engine/sim/frame_output.hpp"

namespace nnm {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kNotSaturated = std::numeric_limits<double>::infinity();

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string at_time(double t_s) {
  std::ostringstream out;
  out.precision(6);
  out << " at t = " << t_s << " s";
  return out.str();
}

std::string newton_metres(double torque_Nm) {
  std::ostringstream out;
  out.precision(6);
  out << torque_Nm << " N m";
  return out.str();
}

// Moves a joint's saturation to `state`, reporting its begin or end; returns whether it changed.
bool switch_saturation(ClosedLoop& loop, int joint, Saturation state, double t, SimulationResult& result) {
  const Saturation before = loop.saturation(joint);
  if (before == state) return false;
  loop.set_saturation(joint, state);
  const std::string name = "the motor of joint '" + loop.arm().model().bodies[joint].joint_name + "'";
  const double limit = loop.torque_limit_Nm(joint);
  if (before != Saturation::none)
    result.events.push_back({t, SimulationEventKind::saturation_end, joint,
                             name + " leaves its torque limit" + at_time(t)});
  if (state != Saturation::none)
    result.events.push_back({t, SimulationEventKind::saturation_begin, joint,
                             name + " saturates at " + newton_metres(state == Saturation::upper ? limit : -limit) +
                                 at_time(t)});
  return true;
}

// The saturation of every joint not in `settled` from its demand at (t, x): at the start and where the phase or the
// contact changed (the demand may jump there). Returns whether any changed.
bool refresh_saturation(ClosedLoop& loop, double t, const Eigen::VectorXd& x, const std::vector<bool>& settled,
                        SimulationResult& result) {
  const std::vector<Saturation> wanted = loop.saturation_at(t, x);
  bool changed = false;
  for (std::size_t i = 0; i < wanted.size(); ++i)
    if (!settled[i]) changed = switch_saturation(loop, static_cast<int>(i), wanted[i], t, result) || changed;
  return changed;
}

// The contacts of a run: each one's window, the plate's work from the quadrature state w_c at its ends, and its peak
// force. The force is smooth within a contact: it is taken at every step's end, and where the parabola through the last
// three of them peaks inside the step just taken, at that vertex from the dense output: the vertex is O(h^2 F''' / F'')
// from the peak, so the force there is short of it by O(h^4), and every value is the force at an integrated state.
class ContactLog {
 public:
  explicit ContactLog(const StateLayout& layout) : work_index_(layout.contact_work()), x_(layout.size()) {}

  void begin(ClosedLoop& loop, double t, const Eigen::VectorXd& x, std::vector<ContactRecord>& contacts) {
    work_at_begin_J_ = x(work_index_);
    const double force_N = loop.contact_force_N(x);
    contacts.push_back({t, t, false, 0.0, force_N});
    samples_ = 0;
    remember(t, force_N);
  }
  void end(double t, const Eigen::VectorXd& x, std::vector<ContactRecord>& contacts, bool ended) {
    ContactRecord& c = contacts.back();
    c.end_s = t;
    c.ended = ended;
    c.dissipated_J = work_at_begin_J_ - x(work_index_);
  }
  // After a step to integrator.time() inside a contact.
  void step(ClosedLoop& loop, const BdfIntegrator& integrator, std::vector<ContactRecord>& contacts) {
    ContactRecord& c = contacts.back();
    const double t = integrator.time();
    if (t <= t_s_[2]) return;  // a root at the step's start: nothing new
    const double force_N = loop.contact_force_N(integrator.state());
    c.peak_force_N = std::max(c.peak_force_N, force_N);
    remember(t, force_N);
    const std::optional<double> t_vertex = vertex_in_last_interval();
    if (!t_vertex) return;
    integrator.interpolate(*t_vertex, x_);
    c.peak_force_N = std::max(c.peak_force_N, loop.contact_force_N(x_));
  }

 private:
  void remember(double t, double force_N) {
    for (int k = 0; k < 2; ++k) {
      t_s_[k] = t_s_[k + 1];
      force_N_[k] = force_N_[k + 1];
    }
    t_s_[2] = t;
    force_N_[2] = force_N;
    samples_ = std::min(samples_ + 1, 3);
  }
  // The maximum of the parabola through the three remembered samples when it lies strictly inside the last interval.
  std::optional<double> vertex_in_last_interval() const {
    if (samples_ < 3) return std::nullopt;
    const double slope_01 = (force_N_[1] - force_N_[0]) / (t_s_[1] - t_s_[0]);
    const double slope_12 = (force_N_[2] - force_N_[1]) / (t_s_[2] - t_s_[1]);
    const double curvature = (slope_12 - slope_01) / (t_s_[2] - t_s_[0]);  // half the second derivative
    if (!(curvature < 0.0)) return std::nullopt;
    // slope_12 is the parabola's slope at the interval's midpoint; it falls by 2 curvature per second.
    const double t_vertex = 0.5 * (t_s_[1] + t_s_[2]) - slope_12 / (2.0 * curvature);
    if (!(t_vertex > t_s_[1] && t_vertex < t_s_[2])) return std::nullopt;
    return t_vertex;
  }

  int work_index_;
  double work_at_begin_J_ = 0.0;
  Eigen::VectorXd x_;
  std::array<double, 3> t_s_{}, force_N_{};  // the last samples, oldest first
  int samples_ = 0;
};

// Reacts to the roots the integrator found at (t, x): events, discrete-state switches, palm marks, contacts. Returns
// true when the dynamics changed (the integrator restarts there) and sets stop for a hard stop.
bool handle_roots(ClosedLoop& loop, const std::vector<int>& found, double t, const Eigen::VectorXd& x,
                  ContactLog& contacts, SimulationResult& result, bool& stop) {
  const bool was_active = loop.contact_active();
  const int phase_before = loop.phase();
  bool below = loop.below_plate(), pushing = loop.plate_pushing();
  bool saturation_changed = false;
  const Model& model = loop.arm().model();
  std::vector<bool> saturation_root(model.bodies.size(), false);
  const auto mark = [&](PalmMark::Kind kind) {
    const SimulationFrame f = loop.frame(t, x);
    result.palm_marks.push_back({kind, t, f.p_WTcp_W, f.q_rad});
  };
  for (std::size_t k = 0; k < found.size(); ++k) {
    if (found[k] == 0) continue;
    ++result.solver.root_events;
    const RootSpec& root = loop.roots()[k];
    const bool rising = found[k] > 0;
    const std::string joint = root.index >= 0 && root.kind != RootKind::phase_switch
                                  ? model.bodies[root.index].joint_name : std::string();
    switch (root.kind) {
      case RootKind::phase_switch:
        loop.enter_phase(root.index);
        result.events.push_back({t, SimulationEventKind::controller_switch, -1,
                                 "switch to " + loop.phase_at(root.index).name + at_time(t)});
        break;
      case RootKind::plate_surface:
        below = !rising;
        if (!rising) mark(PalmMark::Kind::plate_crossing);
        break;
      case RootKind::plate_push:
        pushing = rising;
        break;
      case RootKind::joint_lower:
      case RootKind::joint_upper:
        result.events.push_back({t, rising ? SimulationEventKind::joint_limit_left : SimulationEventKind::joint_limit_reached,
                                 root.index,
                                 std::string(rising ? "left the " : "reached the ") +
                                     (root.kind == RootKind::joint_lower ? "lower" : "upper") + " limit of joint '" +
                                     joint + "'" + at_time(t)});
        break;
      case RootKind::deflection_lower:
      case RootKind::deflection_upper:
        if (rising) break;
        result.events.push_back({t, SimulationEventKind::deflection_bound, root.index,
                                 "the elastic element of joint '" + joint + "' reached its " +
                                     (root.kind == RootKind::deflection_lower ? "lower" : "upper") +
                                     " deflection bound (saturated: a hard stop)" + at_time(t)});
        stop = true;
        break;
      case RootKind::rest_point:
        mark(rising ? PalmMark::Kind::rest_minus : PalmMark::Kind::rest_plus);
        break;
      case RootKind::torque_upper:
      case RootKind::torque_lower: {
        // g = L - u or u + L falls through zero as the demand passes the limit outward, rises as it comes back.
        const Saturation side = root.kind == RootKind::torque_upper ? Saturation::upper : Saturation::lower;
        saturation_changed = switch_saturation(loop, root.index, rising ? Saturation::none : side, t, result) ||
                             saturation_changed;
        saturation_root[root.index] = true;
        break;
      }
    }
  }
  loop.set_plate_flags(below, pushing);
  const bool contact_changed = loop.contact_active() != was_active;
  if (contact_changed) {
    if (loop.contact_active()) contacts.begin(loop, t, x, result.contacts);
    else contacts.end(t, x, result.contacts, true);
    result.events.push_back({t, loop.contact_active() ? SimulationEventKind::contact_begin
                                                      : SimulationEventKind::contact_end,
                             -1, std::string(loop.contact_active() ? "contact with the plate" : "contact ends") +
                                     at_time(t)});
  }
  const bool phase_changed = loop.phase() != phase_before;
  if (contact_changed || phase_changed)
    saturation_changed = refresh_saturation(loop, t, x, saturation_root, result) || saturation_changed;
  return contact_changed || phase_changed || saturation_changed;
}

// The plate crossings among the marks from marks_before on, handed to the strike learning. Returns whether its
// offset (so the dynamics) changed.
bool learn_from_hits(StrikeLearning* learning, const std::vector<PalmMark>& marks, std::size_t marks_before) {
  bool changed = false;
  if (!learning) return changed;
  for (std::size_t k = marks_before; k < marks.size(); ++k)
    if (marks[k].kind == PalmMark::Kind::plate_crossing) changed = learning->record_hit(marks[k].t_s, marks[k].p_WTcp_W) || changed;
  return changed;
}

// The intervals between each joint's saturation_begin and saturation_end events; one still open ends at end_s.
std::vector<SaturationInterval> saturation_intervals(const std::vector<SimulationEvent>& events, int n, double end_s) {
  std::vector<SaturationInterval> intervals;
  std::vector<double> open_since(n, kNotSaturated);
  for (const SimulationEvent& e : events) {
    if (e.kind == SimulationEventKind::saturation_begin) open_since[e.joint] = e.t_s;
    if (e.kind == SimulationEventKind::saturation_end && std::isfinite(open_since[e.joint])) {
      intervals.push_back({e.joint, open_since[e.joint], e.t_s});
      open_since[e.joint] = kNotSaturated;
    }
  }
  for (int i = 0; i < n; ++i)
    if (std::isfinite(open_since[i])) intervals.push_back({i, open_since[i], end_s});
  return intervals;
}

// What the roots at a step's end leave the run to do: go on, restart the integrator there, or end.
enum class AfterRoots { go_on, restart, end };

// Reacts to the roots found at (t, x) (handle_roots) and learns from the hits among them; an end sets the result's
// stop reason (a hard stop also writes its last frame).
AfterRoots react_to_roots(StrikeLearning* learning, ClosedLoop& loop, const std::vector<int>& found, double t,
                          const Eigen::VectorXd& x, ContactLog& contacts, FrameOutput& output,
                          SimulationResult& result) {
  const std::size_t marks_before = result.palm_marks.size();
  bool stop = false;
  const bool roots_changed = handle_roots(loop, found, t, x, contacts, result, stop);
  bool learned = false;
  try {
    learned = learn_from_hits(learning, result.palm_marks, marks_before);
  } catch (const InputError& e) {
    // The moved equilibrium not found: the learned offset has left the arm's static range.
    result.stop_reason = SimulationStopReason::integrator_failure;
    result.stop_message = std::string(e.what()) + at_time(t);
    return AfterRoots::end;
  }
  if (stop) {
    result.stop_reason = SimulationStopReason::deflection_bound;
    result.stop_message = result.events.back().message;
    output.emit(loop.frame(t, x), result.frames);
    return AfterRoots::end;
  }
  return learned || roots_changed ? AfterRoots::restart : AfterRoots::go_on;
}

BdfOptions integrator_options(const IntegratorSettings& settings) {
  BdfOptions options;
  options.rtol = settings.relative_tolerance;
  options.atol = settings.absolute_tolerance;
  options.max_step = settings.max_step_s;
  return options;
}

// Solver statistics, timing and the metrics of a finished run.
void finish(const PreparedScenario& scenario, const SimulationRequest& request, const ClosedLoop& loop,
            long steps, Clock::time_point start, SimulationResult& result) {
  result.end_time_s = result.frames.back().t_s;
  result.integration_time_s = seconds_since(start);  // the metrics below are not part of the integration
  result.realtime_factor = result.integration_time_s > 0.0 ? result.end_time_s / result.integration_time_s : 0.0;
  result.solver.steps = steps;
  result.solver.rhs_evaluations = loop.rhs_evaluations();
  result.solver.jacobian_evaluations = loop.jacobian_evaluations();
  result.metrics = simulation_metrics(result.frames, result.palm_marks, request.metric_windows,
                                      scenario.energy_target_J, scenario.orbit_vertices_rad,
                                      scenario.plant.plate.has_value(),
                                      saturation_intervals(result.events, loop.layout().n, result.end_time_s));
  result.warnings = metric_window_warnings(request.metric_windows, result.end_time_s);
}

}  // namespace

SimulationResult run_scenario(PreparedScenario& scenario, const SimulationRequest& request,
                              const SimulationCallbacks& callbacks, FrameSignals frame_signals) {
  const Clock::time_point start = Clock::now();
  SimulationResult result;
  result.setup = scenario.setup;
  ClosedLoop loop(*scenario.arm, scenario.plant, std::move(scenario.phases),
                  scenario.reference_mode ? Eigen::VectorXd(0.5 * (scenario.reference_mode->q_plus_rad -
                                                                    scenario.reference_mode->q_minus_rad))
                                          : Eigen::VectorXd(),
                  scenario.energy_target_J);
  const int size = loop.layout().size();
  BdfIntegrator integrator(
      size, [&](double t, BdfIntegrator::ConstVectorRef x, BdfIntegrator::VectorRef xdot) { loop.rhs(t, x, xdot); },
      [&](double t, BdfIntegrator::ConstVectorRef x, Eigen::Ref<Eigen::MatrixXd> J) { loop.jacobian(t, x, J); },
      integrator_options(request.integrator));
  // Cancellation and the time limit hold inside one step too (a step can take long on a stiff or exploding loop).
  if (callbacks.cancelled) integrator.set_interrupt(callbacks.cancelled);
  integrator.set_roots(
      static_cast<int>(loop.roots().size()),
      [&](double t, BdfIntegrator::ConstVectorRef x, BdfIntegrator::VectorRef g) { loop.root_values(t, x, g); });
  integrator.reset(0.0, scenario.x0);
  loop.init_plate_flags(scenario.x0);
  refresh_saturation(loop, 0.0, scenario.x0, std::vector<bool>(loop.layout().n, false), result);

  const double duration = request.duration_s;
  FrameOutput output(request, callbacks, loop, frame_signals);
  output.restart(0.0, scenario.x0);
  output.emit(loop.frame(0.0, scenario.x0), result.frames);
  ContactLog contacts(loop.layout());
  if (loop.contact_active()) contacts.begin(loop, 0.0, scenario.x0, result.contacts);
  double next_progress = 0.0;
  long steps_before_reset = 0;
  integrator.set_stop_time(duration);
  while (true) {
    BdfIntegrator::Stop reached = BdfIntegrator::Stop::reached;
    try {
      reached = integrator.step();
      output.emit_until(integrator, reached == BdfIntegrator::Stop::reached, loop, result.frames);
      if (loop.contact_active()) contacts.step(loop, integrator, result.contacts);
    } catch (const IntegrationInterrupted&) {
      result.stop_reason = SimulationStopReason::cancelled;
      result.stop_message = "cancelled" + at_time(integrator.time());
      break;
    } catch (const std::exception& e) {
      // The integrator's failures, and a law that cannot be evaluated on the way (a spring inverse out of reach).
      result.stop_reason = SimulationStopReason::integrator_failure;
      result.stop_message = std::string(e.what()) + at_time(integrator.time());
      break;
    }
    const double t = integrator.time();
    if (reached == BdfIntegrator::Stop::root) {
      const Eigen::VectorXd x = integrator.state();
      const AfterRoots after = react_to_roots(scenario.strike_learning.get(), loop, integrator.roots_found(), t, x,
                                              contacts, output, result);
      if (after == AfterRoots::end) break;
      if (after == AfterRoots::restart) {
        steps_before_reset += integrator.steps();
        integrator.reset(t, x);
        integrator.set_stop_time(duration);
        output.restart(t, x);
      }
    }
    if (t >= duration) break;
    if (callbacks.cancelled && callbacks.cancelled()) {
      result.stop_reason = SimulationStopReason::cancelled;
      result.stop_message = "cancelled" + at_time(t);
      break;
    }
    if (callbacks.on_progress && t >= next_progress) {
      callbacks.on_progress(t / duration, "t = " + std::to_string(t) + " s of " + std::to_string(duration));
      next_progress += 0.01 * duration;
    }
  }
  if (loop.contact_active()) contacts.end(integrator.time(), integrator.state(), result.contacts, false);
  finish(scenario, request, loop, steps_before_reset + integrator.steps(), start, result);
  if (scenario.strike_learning) result.strike_cycles = scenario.strike_learning->cycles();
  return result;
}

}  // namespace nnm
