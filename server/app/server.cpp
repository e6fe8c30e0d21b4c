#include "server/app/server.hpp"

#include <boost/asio/signal_set.hpp>
#include <future>
#include <iostream>

#include "server/http/static_files.hpp"

namespace nnm::app {

Server::Server(ServerConfig config) : config_(std::move(config)) {
  store_ = std::make_unique<store::JobStore>(config_.data_dir);
  models_ = ModelRegistry::scan(config_.models_dir, problems_);
  models_.scan_uploads(config_.data_dir / "models", problems_);
  meshes_ = std::make_unique<assets::MeshCache>(config_.data_dir / "glb");
  blocking_ = std::make_unique<jobs::WorkerPool>(config_.blocking_threads);
  hub_ = std::make_shared<ws::Hub>([this](std::int64_t job) { return jobs_->replay(job); }, *blocking_);
  pacer_ = std::make_unique<jobs::Pacer>([hub = hub_](const jobs::StreamEvent& event) { hub->publish(event); });
  jobs_ = std::make_unique<jobs::JobService>(*store_, *pacer_, config_.jobs);

  auto context = std::make_shared<ApiContext>();
  context->models = &models_;
  context->meshes = meshes_.get();
  context->jobs = jobs_.get();
  context->store = store_.get();
  context->hub = hub_.get();
  context->kinds = job_kinds();
  context->limits = config_.requests;
  auto service = std::make_shared<http::HttpService>();
  add_api_routes(service->router, context);
  add_model_upload_route(service->router, std::make_shared<ModelUploader>(models_, config_.data_dir / "models", config_.uploads));
  service->router.set_fallback(http::static_files_handler(config_.web_dir));
  service->limits = config_.http;
  service->offload = [pool = blocking_.get()](std::function<void()> task) { return pool->submit(std::move(task)); };
  service->upgrade = [hub = hub_, limits = config_.ws](boost::asio::ip::tcp::socket socket, http::Request request) {
    std::make_shared<ws::Session>(std::move(socket), hub, limits)->run(std::move(request));
  };
  const boost::asio::ip::tcp::endpoint endpoint(boost::asio::ip::make_address(config_.host), config_.port);
  listener_ = std::make_shared<http::Listener>(io_, endpoint, service);
  port_ = listener_->local_endpoint().port();
}

Server::~Server() = default;

std::string Server::url() const {
  const bool v6 = config_.host.find(':') != std::string::npos;
  return "http://" + (v6 ? "[" + config_.host + "]" : config_.host) + ":" + std::to_string(port_) + "/";
}

void Server::run_until_signal() {
  std::promise<int> stop;
  boost::asio::signal_set signals(io_, SIGINT, SIGTERM);
  signals.async_wait([&stop](const boost::system::error_code& error, int signal) {
    if (!error) stop.set_value(signal);
  });
  listener_->run();
  std::vector<std::thread> threads;
  for (int i = 0; i < (config_.io_threads < 1 ? 1 : config_.io_threads); ++i) threads.emplace_back([this] { serve_io(); });
  stop.get_future().wait();
  listener_->stop();
  jobs_->shutdown(config_.shutdown_grace);
  io_.stop();
  for (std::thread& thread : threads) thread.join();
  blocking_->shutdown();
}

void Server::serve_io() {
  while (true) {
    try {
      io_.run();
      return;
    } catch (const std::exception& e) {
      std::cerr << "nnm serve: error: a connection's handler failed: " << e.what() << std::endl;
    }
  }
}

}  // namespace nnm::app
