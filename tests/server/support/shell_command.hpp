#pragma once
// A shell command or nnm run to its end, and a JSON file read whole: the CLI tests' helpers.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace nnm::test {

struct CommandOutput {
  int exit_code = -1;  // -1 when the command did not exit normally
  std::string text;    // its stdout (add 2>&1 to the command for stderr too)
};

inline CommandOutput run_shell(const std::string& command) {
  CommandOutput out;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return out;
  std::array<char, 4096> buffer{};
  for (std::size_t got; (got = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0;) out.text.append(buffer.data(), got);
  const int status = ::pclose(pipe);
  out.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

// `nnm <arguments>` (the build's binary), its stdout and stderr together.
inline CommandOutput run_nnm(const std::string& arguments) {
  return run_shell(std::string(NNM_BINARY) + " " + arguments + " 2>&1");
}

inline nlohmann::json read_json(const std::filesystem::path& path) {
  std::ifstream file(path);
  return nlohmann::json::parse(file);
}

}  // namespace nnm::test
