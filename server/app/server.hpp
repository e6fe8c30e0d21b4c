#pragma once
// `nnm serve` assembled: store, models, mesh cache, job service, pacer, WebSocket hub, HTTP listener, I/O threads and
// the blocking pool for what the I/O threads must not wait for.
#include <boost/asio/io_context.hpp>
#include <chrono>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "server/app/api_routes.hpp"
#include "server/app/model_upload.hpp"
#include "server/http/listener.hpp"
#include "server/jobs/worker_pool.hpp"
#include "server/ws/session.hpp"

namespace nnm::app {

struct ServerConfig {
  std::string host = "127.0.0.1";
  unsigned short port = 8080;                          // 0: any free port
  std::filesystem::path data_dir = "nnmlab-data";      // SQLite store and converted meshes
  std::filesystem::path models_dir;                    // scanned for model files
  std::filesystem::path web_dir;                       // the dashboard's files
  int io_threads = 2;
  std::chrono::milliseconds shutdown_grace{5000};      // running jobs get this long to finish on SIGINT / SIGTERM
  int blocking_threads = 4;                            // store reads and writes, mesh conversion, CSV: off the I/O threads
  jobs::JobServiceConfig jobs;
  http::HttpLimits http;
  ws::SessionLimits ws;
  RequestLimits requests;
  ModelUploadLimits uploads;                           // POST /api/models: its body, URDF and zip
};

class Server {
 public:
  // Opens the store, loads the models and binds; throws when it cannot.
  explicit Server(ServerConfig config);
  ~Server();
  std::string url() const;
  unsigned short port() const { return port_; }
  // Model files that did not load (they are left out).
  const std::vector<std::string>& problems() const { return problems_; }
  const ModelRegistry& models() const { return models_; }
  // Serves until SIGINT or SIGTERM, then stops accepting, gives running jobs the grace time (then interrupts them)
  // and returns.
  void run_until_signal();

 private:
  // One I/O thread: an exception out of a handler is a bug; it is logged and the thread goes on serving.
  void serve_io();

  ServerConfig config_;
  std::vector<std::string> problems_;
  std::unique_ptr<store::JobStore> store_;
  ModelRegistry models_;
  std::unique_ptr<assets::MeshCache> meshes_;
  std::shared_ptr<ws::Hub> hub_;
  boost::asio::io_context io_;
  std::unique_ptr<jobs::Pacer> pacer_;     // after io_: stops before the sessions' executors go
  std::unique_ptr<jobs::JobService> jobs_;
  std::unique_ptr<jobs::WorkerPool> blocking_;  // after jobs_ and io_: its tasks use them, so it stops first
  std::shared_ptr<http::Listener> listener_;
  unsigned short port_ = 0;
};

}  // namespace nnm::app
