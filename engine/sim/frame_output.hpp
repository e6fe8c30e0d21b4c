#pragma once
// The frames of a run at every sample time (into the result) and stream time (to on_frame), inside each of the
// integrator's steps: the state from its dense output, the signals that need the loop's evaluation (u, E, d, p_WTcp,
// F) either evaluated there or interpolated between the step ends' evaluations (StepEndHistory).
#include <Eigen/Core>
#include <vector>

#include "engine/sim/closed_loop.hpp"
#include "engine/sim/simulate.hpp"
#include "engine/sim/step_end_history.hpp"
#include "engine/ode/bdf_integrator.hpp"

namespace nnm {

// How a frame's evaluated signals are found between step ends.
enum class FrameSignals {
  // Interpolated through the step ends in steps at least a frame spacing long, else exact: the error is that of the
  // state's own interpolation (frame_output.cpp).
  interpolated,
  exact,  // the loop evaluated at every frame's interpolated state
};

class FrameOutput {
 public:
  FrameOutput(const SimulationRequest& request, const SimulationCallbacks& callbacks, const ClosedLoop& loop,
              FrameSignals signals);

  // A frame outside the grid: the first one, or the last one of a hard stop.
  void emit(SimulationFrame frame, std::vector<SimulationFrame>& frames);
  // The integrator (re)started at (t, x): the step ends before it are no longer part of the solution's polynomial.
  void restart(double t, const Eigen::Ref<const Eigen::VectorXd>& x);
  // The frames up to integrator.time() after a call to step(); step_end: it ended at a step's end (not at a root
  // inside it), whose state integrator.state() is the converged one.
  void emit_until(const BdfIntegrator& integrator, bool step_end, ClosedLoop& loop,
                  std::vector<SimulationFrame>& frames);

 private:
  // The k-th sample (the grid's, then duration) or stream time; infinite past them.
  double sample_time(long k) const;
  double stream_time(long k) const;
  // How many frames emit_until(t) writes.
  long frames_until(double t) const;

  const SimulationCallbacks& callbacks_;
  bool streaming_;
  FrameSignals signals_;
  double sample_dt_, stream_dt_;
  long sample_count_, stream_count_;
  double last_sample_s_;          // duration when it is not on the sample grid (its final state), else infinite
  double frame_spacing_s_;        // the shorter of the two grids' spacings
  long next_sample_ = 1, next_stream_ = 1;
  Eigen::VectorXd x_out_, signals_out_;
  SimulationFrame stream_frame_;  // a stream time between samples
  SimulationFrame node_frame_;    // a step end's evaluation
  StepEndHistory history_;
};

}  // namespace nnm
