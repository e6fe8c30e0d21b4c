#include "server/app/serve_command.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <thread>

#include "engine/common/errors.hpp"
#include "server/app/model_warnings_output.hpp"
#include "server/app/server.hpp"
#include "server/cli/options.hpp"

namespace nnm::app {
namespace {

const cli::CommandSpec kSpec{
    "serve",
    "serve the dashboard: REST and WebSocket API (docs/api.md) on one port",
    {
        {"host", "ADDR", "address to listen on (default 127.0.0.1: this machine only)"},
        {"port", "N", "TCP port (default 8080; 0 = any free port, printed)"},
        {"data", "DIR", "store of requests, jobs, results and converted meshes (default ./nnmlab-data)"},
        {"models", "DIR", "directory scanned for model files; id = file name without .json (default <repo>/meshes)"},
        {"web", "DIR", "the dashboard's files (default <repo>/web)"},
        {"io-threads", "N", "threads serving connections (default 2)"},
        {"workers", "N", "jobs computed at once (default 2); they share the cores: a modes job gets cores / N threads"},
        {"queue", "N", "jobs that may wait for a worker; beyond, POST answers 429 (default 16)"},
        {"job-timeout", "S", "a job running longer is stopped and failed [s] (default 600)"},
        {"shutdown-grace", "S", "on SIGINT/SIGTERM, running jobs get this long to finish before they are interrupted [s] (default 5)"},
        {"max-energy", "J", "largest energy a request may ask for [J] (default 50)"},
        {"max-points", "N", "largest max_points of a modes request (default 200)"},
        {"max-duration", "S", "longest simulation [s] (default 120)"},
        {"max-upload", "MIB", "largest POST /api/models body: URDF, model file and base64 mesh zip [MiB] (default 48; other requests: 1 MiB)"},
        {"request-timeout", "S", "a request must arrive whole within this long of the connection or of the last answer, else it is answered 408 (an idle connection just closes) [s] (default 30)"},
        {"ws-ping-timeout", "S", "a WebSocket client silent this long (no pong either) is dropped [s] (default 20)"},
    }};

int count_option(const cli::Options& options, const std::string& name, int fallback, int lowest, int highest) {
  if (!options.has(name)) return fallback;
  const double value = options.number(name);
  if (value != std::floor(value) || value < lowest || value > highest)
    throw InputError("--" + name, "must be an integer in " + std::to_string(lowest) + " .. " + std::to_string(highest));
  return static_cast<int>(value);
}

double positive_option(const cli::Options& options, const std::string& name, double fallback) {
  if (!options.has(name)) return fallback;
  const double value = options.number(name);
  if (!(value > 0.0)) throw InputError("--" + name, "must be positive");
  return value;
}

std::chrono::milliseconds milliseconds(double seconds) {
  return std::chrono::milliseconds(static_cast<long long>(std::llround(seconds * 1000.0)));
}

ServerConfig config_from(const cli::Options& options) {
  const std::filesystem::path repo = NNM_SOURCE_DIR;
  ServerConfig config;
  config.host = options.optional_value("host").value_or(config.host);
  config.port = static_cast<unsigned short>(count_option(options, "port", 8080, 0, 65535));
  config.data_dir = options.optional_value("data").value_or("nnmlab-data");
  config.models_dir = options.optional_value("models").value_or((repo / "meshes").string());
  config.web_dir = options.optional_value("web").value_or((repo / "web").string());
  config.io_threads = count_option(options, "io-threads", 2, 1, 64);
  config.jobs.workers = count_option(options, "workers", 2, 1, 64);
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  config.requests.threads_per_job = std::max(1, cores / config.jobs.workers);
  config.jobs.queue_capacity = static_cast<std::size_t>(count_option(options, "queue", 16, 0, 100000));
  config.jobs.time_limit = milliseconds(positive_option(options, "job-timeout", 600.0));
  config.shutdown_grace = milliseconds(options.has("shutdown-grace") ? options.number("shutdown-grace") : 5.0);
  if (config.shutdown_grace.count() < 0) throw InputError("--shutdown-grace", "must not be negative");
  config.requests.max_energy_J = positive_option(options, "max-energy", config.requests.max_energy_J);
  config.requests.max_points = count_option(options, "max-points", config.requests.max_points, 1, 1000000);
  config.requests.max_duration_s = positive_option(options, "max-duration", config.requests.max_duration_s);
  const int upload_MiB = count_option(options, "max-upload", static_cast<int>(config.uploads.max_body_bytes >> 20), 1, 1024);
  config.uploads.max_body_bytes = std::uint64_t(upload_MiB) << 20;
  config.ws.ping_timeout = std::chrono::seconds(count_option(options, "ws-ping-timeout", 20, 1, 3600));
  config.http.request_timeout = std::chrono::seconds(
      count_option(options, "request-timeout", static_cast<int>(config.http.request_timeout.count()), 1, 3600));
  return config;
}

}  // namespace

int run_serve_command(const std::vector<std::string>& args) {
  std::string help;
  const std::optional<cli::Options> options = cli::parse_options(kSpec, args, help);
  if (!options) {
    std::cout << help;
    return 0;
  }
  Server server(config_from(*options));
  for (const std::string& problem : server.problems()) std::cerr << "nnm serve: warning: model left out: " << problem << "\n";
  print_model_warnings(server.models(), std::cerr);
  std::cout << "nnm serve: listening on " << server.url() << std::endl;
  server.run_until_signal();
  std::cout << "nnm serve: stopped" << std::endl;
  return 0;
}

}  // namespace nnm::app
