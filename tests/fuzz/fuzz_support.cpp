#include "fuzz_support.hpp"

namespace nnm::fuzz {

const Robot& david_arm() {
  static const Robot robot = load_robot(NNM_SOURCE_DIR "/meshes/david_arm/david_arm.json");
  return robot;
}

}  // namespace nnm::fuzz
