#pragma once
// The integrator loop of simulate(): BDF (engine/ode) with the closed loop's exact Jacobian, dense output at the
// sample rate and the stream rate, root finding for every switch and event, cancellation, then the metrics.
#include "engine/sim/frame_output.hpp"
#include "engine/sim/scenario_setup.hpp"
#include "engine/sim/simulate.hpp"

namespace nnm {

// frame_signals: how the frames between step ends find u, E, d, p_WTcp and F (exact: for checking the default).
SimulationResult run_scenario(PreparedScenario& scenario, const SimulationRequest& request,
                              const SimulationCallbacks& callbacks,
                              FrameSignals frame_signals = FrameSignals::interpolated);

}  // namespace nnm
