// A model file and its URDF through load_robot, the entry of every CLI command and of the server's model registry.
// The input is the model JSON, a line "---- urdf ----", then the URDF text; both are written to a scratch directory of
// this process (load_robot reads files only), as model.json and robot.urdf (the seeds name "urdf": "robot.urdf").
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string_view>

#include "fuzz_support.hpp"

namespace {

constexpr std::string_view kSeparator = "\n---- urdf ----\n";

// Removed when the fuzzer exits normally; a crash leaves it in the temp directory.
class ScratchDir {
 public:
  ScratchDir() : path_(std::filesystem::temp_directory_path() / ("nnm-fuzz-model-" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

void write_file(const std::filesystem::path& path, std::string_view text) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  file.write(text.data(), static_cast<std::streamsize>(text.size()));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const ScratchDir scratch;
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::size_t separator = input.find(kSeparator);
  const std::string_view model_json = input.substr(0, separator);
  const std::string_view urdf = separator == std::string_view::npos ? std::string_view() : input.substr(separator + kSeparator.size());
  write_file(scratch.path() / "model.json", model_json);
  write_file(scratch.path() / "robot.urdf", urdf);
  nnm::fuzz::expecting_input_errors([&] { nnm::load_robot(scratch.path() / "model.json"); });
  return 0;
}
