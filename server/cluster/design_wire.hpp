#pragma once
// A design's tasks and their outcomes between MPI processes: JSON with every number exact (radians, not the result's
// degrees; nlohmann writes doubles as their shortest round-trip text), so that a setup evaluated on another process
// gives bit for bit the numbers this process would.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/design/design.hpp"

namespace nnm::cluster {

std::string task_to_wire(const DesignTask& task);
DesignTask task_from_wire(const std::string& text);

// A task's outcome: its number and its evaluated setups.
struct TaskOutcome {
  int number = 0;
  std::vector<DesignSample> samples;
};

std::string outcome_to_wire(const TaskOutcome& outcome);
TaskOutcome outcome_from_wire(const std::string& text);

}  // namespace nnm::cluster
