#include "engine/sim/frame_output.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace nnm {
namespace {

constexpr double kNever = std::numeric_limits<double>::infinity();

// A frame's evaluated signals as one vector: u (n), E, d, p_WTcp_W (3), F.
int signal_count(int n) { return n + 6; }

void pack_signals(const SimulationFrame& f, Eigen::Ref<Eigen::VectorXd> s) {
  const Eigen::Index n = f.u_Nm.size();
  s.head(n) = f.u_Nm;
  s(n) = f.energy_J;
  s(n + 1) = f.link_damping_Nms_rad;
  s.segment<3>(n + 2) = f.p_WTcp_W;
  s(n + 5) = f.contact_force_N;
}

void unpack_signals(const Eigen::Ref<const Eigen::VectorXd>& s, SimulationFrame& f) {
  const Eigen::Index n = s.size() - 6;
  f.u_Nm = s.head(n);
  f.energy_J = s(n);
  f.link_damping_Nms_rad = s(n + 1);
  f.p_WTcp_W = s.segment<3>(n + 2);
  f.contact_force_N = s(n + 5);
}

}  // namespace

FrameOutput::FrameOutput(const SimulationRequest& request, const SimulationCallbacks& callbacks,
                         const ClosedLoop& loop, FrameSignals signals)
    : callbacks_(callbacks),
      streaming_(static_cast<bool>(callbacks.on_frame) && callbacks.frame_rate_Hz > 0.0),
      signals_(signals),
      sample_dt_(1.0 / request.sample_rate_Hz),
      stream_dt_(streaming_ ? 1.0 / callbacks.frame_rate_Hz : 0.0),
      sample_count_(static_cast<long>(std::floor(request.duration_s / sample_dt_ + 1e-9))),
      stream_count_(streaming_ ? static_cast<long>(std::floor(request.duration_s / stream_dt_ + 1e-9)) : 0),
      last_sample_s_(request.duration_s - sample_count_ * sample_dt_ > 1e-9 * sample_dt_ ? request.duration_s : kNever),
      frame_spacing_s_(streaming_ ? std::min(sample_dt_, stream_dt_) : sample_dt_),
      x_out_(loop.layout().size()),
      signals_out_(signal_count(loop.layout().n)),
      history_(loop.layout().size(), signal_count(loop.layout().n)) {}

void FrameOutput::emit(SimulationFrame frame, std::vector<SimulationFrame>& frames) {
  if (frames.empty()) frames.reserve(static_cast<std::size_t>(sample_count_ + 3));
  frames.push_back(std::move(frame));
  if (streaming_) callbacks_.on_frame(frames.back());
}

void FrameOutput::restart(double t, const Eigen::Ref<const Eigen::VectorXd>& x) { history_.restart(t, x); }

double FrameOutput::sample_time(long k) const {
  if (k <= sample_count_) return k * sample_dt_;
  return k == sample_count_ + 1 ? last_sample_s_ : kNever;
}

double FrameOutput::stream_time(long k) const { return k <= stream_count_ ? k * stream_dt_ : kNever; }

long FrameOutput::frames_until(double t) const {
  const double slack = 1e-12 * std::max(1.0, t);
  long sample = next_sample_, stream = next_stream_, count = 0;
  while (true) {
    const double t_out = std::min(sample_time(sample), stream_time(stream));
    if (t_out > t + slack) return count;
    if (t_out == sample_time(sample)) ++sample;
    if (t_out == stream_time(stream)) ++stream;
    ++count;
  }
}

// Why interpolating the signals s(x) (u, E, d, p_WTcp, F) costs no accuracy: in a step of length h and order q the
// state at a frame is the integrator's polynomial of degree q, off the solution by O(h^(q+1) x^(q+1)), the size its
// error test holds near the tolerance, and s at that state inherits it through ds/dx. The degree-q polynomial through
// s at the last q + 1 step ends (converged states) is off by h^(q+1) s^(q+1) w(t) / (q + 1)! (w(t) = prod (t - t_i) /
// h^(q+1), at most 17 inside the last of equal steps, q <= 5), the same order and, for signals that change on the
// state's time scale, the same size. test_sim_frame_signals checks it against the exact evaluation.
void FrameOutput::emit_until(const BdfIntegrator& integrator, bool step_end, ClosedLoop& loop,
                             std::vector<SimulationFrame>& frames) {
  const double t = integrator.time();
  if (step_end) history_.push(t, integrator.state());
  const long count = frames_until(t);
  if (count == 0) return;
  // A step at least a frame spacing long interpolates from one new evaluation, at its end (the first one after short
  // steps up to q + 1); short steps (contacts, restarts), whose ends outnumber the frames, evaluate at the frames. The
  // rule reads the step sequence only, never timing.
  const int order = integrator.last_order();
  const bool interpolated =
      signals_ == FrameSignals::interpolated && step_end && history_.last_step_s() >= frame_spacing_s_;
  if (interpolated)
    history_.prepare(order, [&](double t_s, const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> s) {
      loop.frame(t_s, x, node_frame_);
      pack_signals(node_frame_, s);
    });
  for (long k = 0; k < count; ++k) {
    const double t_sample = sample_time(next_sample_), t_stream = stream_time(next_stream_);
    const double t_out = std::min(t_sample, t_stream);
    const double t_state = std::min(t_out, t);
    integrator.interpolate(t_state, x_out_);
    const bool sample = t_out == t_sample;
    SimulationFrame& f = sample ? frames.emplace_back() : stream_frame_;  // frames has room for every sample
    if (interpolated) {
      loop.frame_state(t_out, x_out_, f);
      history_.interpolate(t_state, signals_out_);
      unpack_signals(signals_out_, f);
    } else {
      loop.frame(t_out, x_out_, f);
    }
    if (t_out == t_stream) {
      callbacks_.on_frame(f);
      ++next_stream_;
    }
    if (sample) ++next_sample_;
  }
}

}  // namespace nnm
