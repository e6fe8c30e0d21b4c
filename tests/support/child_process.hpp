#pragma once
// A peer program run as a child process by a benchmark (AUTO-07p, an older nnm): its wall time, and its CPU time from
// wait4, which the shared machine's waiting does not inflate.
#include <sys/resource.h>

#include <filesystem>
#include <string>
#include <vector>

namespace nnm::bench {

struct ChildTiming {
  double wall_s = 0.0;
  double cpu_s = 0.0;  // user + system of the child
};

// Runs executable with args in dir, its stdout (and stderr) into dir / output_name, with the given environment
// (NAME=value entries); throws std::runtime_error when it cannot start or exits non-zero.
ChildTiming run_child(const std::string& executable, const std::vector<std::string>& args,
                      const std::filesystem::path& dir, const std::string& output_name,
                      const std::vector<std::string>& environment);

// User + system time of a rusage.
double cpu_seconds(const rusage& usage);

// This process's environment.
std::vector<std::string> current_environment();

}  // namespace nnm::bench
