// A POST body of /api/modes, /api/simulations or /api/comparisons, read and checked as the server's *_job.cpp prepare
// does up to the cache key, with the engine's request checks (the server's own limits, server/app, left out): the
// input's first line names the endpoint, the rest is the body.
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "engine/modes/equilibrium.hpp"
#include "engine/sim/request_checks.hpp"
#include "fuzz_support.hpp"
#include "server/api/comparison_json.hpp"
#include "server/api/modes_json.hpp"
#include "server/api/simulation_json.hpp"

namespace nnm::fuzz {
namespace {

constexpr const char* kModelId = "david_arm";

void modes(const nlohmann::json& body, const Robot& robot) {
  const ModesRequest request = api::modes_request_from_json(body, robot);
  checked_equilibrium(robot, request.setup);
  api::canonical_modes_json(request, kModelId).dump();
}

void simulations(const nlohmann::json& body, const Robot& robot) {
  const SimulationRequest request = api::simulation_request_from_json(body, robot);
  check_simulation_request(robot, request);
  api::canonical_simulation_json(request, kModelId).dump();
}

void comparisons(const nlohmann::json& body, const Robot& robot) {
  const ComparisonRequest request = api::comparison_request_from_json(body, robot);
  check_comparison_request(robot, request);
  api::canonical_comparison_json(request, kModelId).dump();
}

struct Endpoint {
  std::string_view name;
  void (*read)(const nlohmann::json& body, const Robot& robot);
};
constexpr Endpoint kEndpoints[] = {{"modes", modes}, {"simulations", simulations}, {"comparisons", comparisons}};

}  // namespace
}  // namespace nnm::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace nnm::fuzz;
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::size_t newline = input.find('\n');
  if (newline == std::string_view::npos) return 0;
  for (const Endpoint& endpoint : kEndpoints) {
    if (input.substr(0, newline) != endpoint.name) continue;
    // As the server's parse_body: anything but a JSON object is answered before the request readers.
    const nlohmann::json body = nlohmann::json::parse(input.substr(newline + 1), nullptr, false);
    if (body.is_discarded() || !body.is_object()) return 0;
    expecting_api_errors([&] { endpoint.read(body, david_arm()); });
  }
  return 0;
}
