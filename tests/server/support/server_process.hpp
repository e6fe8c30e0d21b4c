#pragma once
// `nnm serve` as a child process on a free loopback port (--port 0; the port is read from the URL it prints).
#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace nnm::test {

// A fresh directory under the build tree for one test process's data (removed first if it exists, and when the
// process ends with its tests passed).
std::filesystem::path scratch_dir(const std::string& name);

class ServerProcess {
 public:
  // Starts `nnm serve --port 0 --data data_dir <extra>` and waits (up to 60 s) for its URL; throws when it fails.
  ServerProcess(const std::filesystem::path& data_dir, const std::vector<std::string>& extra_args = {});
  // SIGTERM, then SIGKILL if it has not exited within 30 s.
  ~ServerProcess();
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;
  unsigned short port() const { return port_; }
  // Sends the signal and waits for the exit; returns the exit code (128 + signal when killed by one), -1 on timeout.
  int stop(int signal, std::chrono::seconds timeout = std::chrono::seconds(30));
  // Everything it printed on stdout so far.
  std::string output() const;

 private:
  pid_t pid_ = -1;
  int stdout_fd_ = -1;
  unsigned short port_ = 0;
  mutable std::mutex mutex_;
  std::string output_;
  std::thread reader_;
};

}  // namespace nnm::test
