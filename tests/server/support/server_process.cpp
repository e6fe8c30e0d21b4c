#include "tests/server/support/server_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <stdexcept>

#include "tests/support/scratch_dirs.hpp"

namespace nnm::test {

std::filesystem::path scratch_dir(const std::string& name) {
  // Kept when a test failed, to look at. Destroyed before GoogleTest's UnitTest, created before the first test.
  static ScratchDirs dirs([] { return !::testing::UnitTest::GetInstance()->Passed(); });
  // Per process: ctest runs the tests of one suite in parallel processes, each with its own server and store.
  const std::filesystem::path dir =
      std::filesystem::path(NNM_BUILD_DIR) / "server-test-data" / (name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  dirs.add(dir);
  return dir;
}

namespace {

// The port of the "listening on http://HOST:PORT/" line, 0 until the whole line is there.
unsigned short port_in(const std::string& output) {
  const std::string marker = "listening on http://";
  const std::size_t start = output.find(marker);
  if (start == std::string::npos) return 0;
  const std::size_t end = output.find("/\n", start + marker.size());
  if (end == std::string::npos) return 0;
  const std::size_t colon = output.rfind(':', end);
  if (colon == std::string::npos || colon < start) return 0;
  return static_cast<unsigned short>(std::stoi(output.substr(colon + 1, end - colon - 1)));
}

}  // namespace

ServerProcess::ServerProcess(const std::filesystem::path& data_dir, const std::vector<std::string>& extra_args) {
  std::vector<std::string> args = {NNM_BINARY, "serve", "--port", "0", "--data", data_dir.string()};
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  int pipe_fds[2];
  if (pipe(pipe_fds) != 0) throw std::runtime_error("pipe failed");
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    dup2(pipe_fds[1], STDOUT_FILENO);
    close(pipe_fds[0]);
    close(pipe_fds[1]);
    std::vector<char*> argv;
    for (std::string& arg : args) argv.push_back(arg.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  close(pipe_fds[1]);
  stdout_fd_ = pipe_fds[0];
  // Read the first lines here until the URL appears, then hand the pipe to a thread that keeps draining it.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  std::string seen;
  while (port_ == 0) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    pollfd poll_fd{stdout_fd_, POLLIN, 0};
    if (left.count() <= 0 || poll(&poll_fd, 1, static_cast<int>(left.count())) <= 0) break;
    char buffer[4096];
    const ssize_t got = read(stdout_fd_, buffer, sizeof buffer);
    if (got <= 0) break;
    seen.append(buffer, static_cast<std::size_t>(got));
    port_ = port_in(seen);
  }
  output_ = seen;
  if (port_ == 0) {
    stop(SIGKILL);
    throw std::runtime_error("nnm serve did not print its URL; it printed: " + seen);
  }
  reader_ = std::thread([this] {
    char buffer[4096];
    ssize_t got;
    while ((got = read(stdout_fd_, buffer, sizeof buffer)) > 0) {
      std::lock_guard lock(mutex_);
      output_.append(buffer, static_cast<std::size_t>(got));
    }
  });
}

int ServerProcess::stop(int signal, std::chrono::seconds timeout) {
  if (pid_ <= 0) return -1;
  kill(pid_, signal);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  int status = 0;
  while (true) {
    const pid_t done = waitpid(pid_, &status, WNOHANG);
    if (done == pid_) break;
    if (std::chrono::steady_clock::now() > deadline) return -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  pid_ = -1;
  if (reader_.joinable()) reader_.join();
  if (stdout_fd_ >= 0) close(stdout_fd_);
  stdout_fd_ = -1;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

ServerProcess::~ServerProcess() {
  if (pid_ > 0 && stop(SIGTERM) == -1 && pid_ > 0) stop(SIGKILL);
  if (reader_.joinable()) reader_.join();
  if (stdout_fd_ >= 0) close(stdout_fd_);
}

std::string ServerProcess::output() const {
  std::lock_guard lock(mutex_);
  return output_;
}

}  // namespace nnm::test
