#pragma once
// Every metric of physics.md 5 for one simulation, from its frames and palm marks: the one definition that tests,
// CLI and server report.
#include <Eigen/Core>
#include <vector>

#include "engine/metrics/simulation_record.hpp"

namespace nnm {

// energy_target_J NaN: no energy error; orbit_vertices_rad empty: no distance to the mode. With impacts the palm
// is sampled at the downward crossings of z*, else at the modal rest points on the side where the palm is lower
// (where a hammer hits); both after the settling time. saturation: the intervals at a torque limit.
SimulationMetrics simulation_metrics(const std::vector<SimulationFrame>& frames, const std::vector<PalmMark>& marks,
                                     const MetricWindows& windows, double energy_target_J,
                                     const Eigen::MatrixXd& orbit_vertices_rad, bool impacts,
                                     const std::vector<SaturationInterval>& saturation = {});

}  // namespace nnm
