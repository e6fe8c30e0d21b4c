// `nnm design` under `mpirun -n 2` (server/cluster): the candidates and every sample equal the one-process run's for
// the same seed, the result says it ran on two processes and rank 1 did evaluate tasks; a rank that cannot read its
// inputs ends both ranks, non-zero, with one error line. Skipped when mpirun is absent (a failing mpirun run fails),
// and in sanitizer builds (Open MPI's own allocations at exit are not ours to suppress).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

#include "tests/server/support/shell_command.hpp"

namespace nnm::test {
namespace {

namespace fs = std::filesystem;

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

// Two free variables, 16 samples, a short polish at a small energy, one thread per process.
nlohmann::json small_spec() {
  return nlohmann::json::parse(R"({"sigma_deg": [5, 5, [2, 8], [4, 6]], "q_eq_deg": [-26, 9, 7.5, 79],
      "target": {"energy": 0.02, "frequency_hz": 6, "palm_direction": [0, 0, 1]},
      "samples": 16, "continued": 6, "refine": 2, "polish_evaluations": 4, "seed": 7, "threads": 1})");
}

std::string read_text(const fs::path& path) {
  std::ostringstream text;
  text << std::ifstream(path).rdbuf();
  return text.str();
}

// The exit status of a shell command (124: the timeout that keeps a hanging run from hanging the test).
int exit_status(const std::string& command) {
  const int status = std::system(("timeout 240 " + command).c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

class DesignMpi : public testing::Test {
 protected:
  void SetUp() override {
    if (kSanitized) GTEST_SKIP() << "the MPI run is checked in the plain build only";
    if (std::system("command -v mpirun > /dev/null 2>&1") != 0) GTEST_SKIP() << "mpirun not found (apt install openmpi-bin)";
    dir_ = fs::temp_directory_path() / ("nnm_design_mpi_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    std::ofstream(dir_ / "spec.json") << small_spec().dump();
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  // `nnm design` of spec.json up to its --out argument.
  std::string design(const std::string& spec = "spec.json") const {
    return std::string(NNM_BINARY) + " design --model " + NNM_SOURCE_DIR + "/meshes/david_arm/david_arm.json --spec " +
           (dir_ / spec).string() + " --out ";
  }
  std::string quiet() const { return " > /dev/null 2> " + (dir_ / "err.txt").string(); }
  // Rank 0 on spec.json, rank 1 on rank1_spec (Open MPI's MPMD form: one command per rank): both must end, non-zero.
  // Returns their stderr.
  std::string failed_run(const std::string& rank1_spec) const {
    const std::string out = (dir_ / "out.json").string();
    const int status = exit_status(kMpirun + std::string("-n 1 ") + design() + out + " : -n 1 " + design(rank1_spec) +
                                   out + quiet());
    EXPECT_NE(status, 0);
    EXPECT_NE(status, 124) << "a rank hangs";
    return read_text(dir_ / "err.txt");
  }
  static constexpr const char* kMpirun = "mpirun --oversubscribe --allow-run-as-root ";
  fs::path dir_;
};

TEST_F(DesignMpi, TwoProcessesGiveTheOneProcessCandidates) {
  ASSERT_EQ(exit_status(design() + (dir_ / "one.json").string() + quiet()), 0) << read_text(dir_ / "err.txt");
  ASSERT_EQ(exit_status(kMpirun + std::string("-n 2 ") + design() + (dir_ / "two.json").string() + quiet()), 0)
      << read_text(dir_ / "err.txt");
  // Rank 1 took part: its share line counts the tasks it evaluated.
  const std::string err = read_text(dir_ / "err.txt");
  // Plain string search, not <regex>: gcc 12 -Werror stops the ASan build with maybe-uninitialized inside it.
  const std::string share = "rank 1 evaluated ";
  const std::size_t at = err.find(share);
  ASSERT_NE(at, std::string::npos) << err;
  EXPECT_GT(std::stoi(err.substr(at + share.size())), 0) << err;
  const nlohmann::json one = read_json(dir_ / "one.json"), two = read_json(dir_ / "two.json");
  ASSERT_TRUE(one["found"].get<bool>()) << one["message"];
  EXPECT_EQ(one["timing"]["processes"], 1);
  EXPECT_EQ(two["timing"]["processes"], 2);
  EXPECT_EQ(two["candidates"], one["candidates"]);  // bitwise: the same computations, exact numbers on the wire
  EXPECT_EQ(two["samples"], one["samples"]);
  EXPECT_EQ(two["timing"]["evaluations"], one["timing"]["evaluations"]);
}

// Rank 1 given a spec path it cannot read: both ranks end, the run exits non-zero, and one line says which rank failed
// and why.
TEST_F(DesignMpi, ARankThatCannotReadItsInputsEndsEveryRank) {
  const std::string err = failed_run("missing.json");
  const std::string error_line = "nnm design: error: ";
  const std::size_t first = err.find(error_line);
  EXPECT_NE(first, std::string::npos) << err;
  EXPECT_EQ(err.find(error_line, first + 1), std::string::npos) << err;  // one error line, not one per rank
  EXPECT_NE(err.find("nnm design: error: rank 1: --spec: cannot read"), std::string::npos) << err;
}

// Rank 1 given another (valid) spec would evaluate rank 0's setups against its own target: refused before the design.
TEST_F(DesignMpi, ARankWithOtherInputsIsRefused) {
  nlohmann::json other = small_spec();
  other["target"]["energy"] = 0.03;
  std::ofstream(dir_ / "other.json") << other.dump();
  const std::string err = failed_run("other.json");
  EXPECT_NE(err.find("nnm design: error: rank 1: its spec or model files differ from rank 0's"), std::string::npos) << err;
}

}  // namespace
}  // namespace nnm::test
