#pragma once
// A kind of job the REST API accepts (modes, simulation, comparison): how a POST body becomes a job and a result a CSV.
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "server/app/model_registry.hpp"
#include "server/jobs/job_service.hpp"

namespace nnm::app {

// The server's bounds on requests, beyond what the model allows (422 naming the field when exceeded).
struct RequestLimits {
  double max_energy_J = 50.0;            // modes max_energy, simulation and comparison target energies
  int max_points = 200;                  // modes max_points per generator
  double max_duration_s = 120.0;         // simulation and comparison duration (frames: the engine's ScenarioBounds)
  int threads_per_job = 1;               // engine threads of one job: the cores shared by nnm serve --workers
};

struct JobKind {
  std::string name;  // "modes": the POST path is /api/<plural>, the job's kind this name
  std::string path;  // "/api/modes"
  // A job from the POST body (a JSON object; "model" already resolved). Throws InputError or api::ApiException
  // naming the field.
  std::function<jobs::JobSpec(const nlohmann::json& body, const ModelEntry& model, const RequestLimits& limits)> prepare;
  // The CSV of a stored result of this kind.
  std::function<std::string(const nlohmann::json& result)> csv;
};

// POST /api/modes, /api/simulations, /api/comparisons, /api/designs.
JobKind modes_job_kind();
JobKind simulation_job_kind();
JobKind comparison_job_kind();
JobKind design_job_kind();
JobKind plate_sweep_job_kind();   // POST /api/plate_sweeps

// Every kind the server offers.
std::vector<JobKind> job_kinds();

}  // namespace nnm::app
