#pragma once
// The integrator loop of simulate(): CVODE BDF with the closed loop's exact Jacobian, dense output at the sample rate
// and the stream rate, root finding for every switch and event, cancellation, then the metrics.
#include "engine/sim/scenario_setup.hpp"
#include "engine/sim/simulate.hpp"

namespace nnm {

SimulationResult run_scenario(PreparedScenario& scenario, const SimulationRequest& request,
                              const SimulationCallbacks& callbacks);

}  // namespace nnm
