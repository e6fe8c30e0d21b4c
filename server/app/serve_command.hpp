#pragma once
// `nnm serve`: the REST + WebSocket server of the dashboard.
#include <string>
#include <vector>

namespace nnm::app {

// Parses the options, serves until SIGINT / SIGTERM, returns 0 (2 for bad options, via InputError).
int run_serve_command(const std::vector<std::string>& args);

}  // namespace nnm::app
