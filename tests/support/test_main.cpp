// GoogleTest main shared by every engine test: any engine warning fails the running test (MuJoCo's fixture idea).
#include <gtest/gtest.h>

#include "engine/common/warnings.hpp"

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  nnm::set_warning_handler([](const std::string& message) { ADD_FAILURE() << "engine warning: " << message; });
  return RUN_ALL_TESTS();
}
