// A scenario file of `nnm simulate --scenario`, read as server/cli/simulate_command.cpp does: any JSON value (the CLI
// does not first check for an object), then the scenario reader against the David-like arm.
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string_view>

#include "fuzz_support.hpp"
#include "server/api/simulation_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace nnm;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  fuzz::expecting_input_errors([&] {
    nlohmann::json scenario;
    try {
      scenario = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {  // as read_scenario: parse_error, and out_of_range for 1e400
      throw InputError("--scenario", std::string("not valid JSON: ") + e.what());
    }
    const SimulationRequest request = api::simulation_request_from_json(scenario, fuzz::david_arm());
    api::canonical_simulation_json(request, "david_arm").dump();
  });
  return 0;
}
