// A scenario file of `nnm simulate --scenario`, read as server/cli/simulate_command.cpp does: any JSON value (the CLI
// does not first check for an object), then the scenario reader against the David-like arm.
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string_view>

#include "fuzz_support.hpp"
#include "engine/model/json_fields.hpp"
#include "server/api/simulation_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace nnm;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  fuzz::expecting_input_errors([&] {
    const nlohmann::json scenario = json_fields::parse_document(text, "--scenario", "the scenario");  // as read_scenario
    const SimulationRequest request = api::simulation_request_from_json(scenario, fuzz::david_arm());
    api::canonical_simulation_json(request, "david_arm").dump();
  });
  return 0;
}
