#pragma once
// The fixture of the parameterised dynamics tests: the model of a dynamics case (dynamics_cases.hpp) and a seeded rng.
#include <gtest/gtest.h>

#include <optional>
#include <random>
#include <string>

#include "support/dynamics_cases.hpp"

namespace nnm::test {

class DynamicsCaseTest : public testing::TestWithParam<std::string> {
 protected:
  explicit DynamicsCaseTest(unsigned seed) : rng_(seed) {}
  void SetUp() override {
    std::optional<Model> model = load_case_model(GetParam());
    if (!model) GTEST_SKIP() << "URDF for " << GetParam() << " not present";
    model_ = std::move(*model);
  }

  Model model_;
  std::mt19937 rng_;
};

}  // namespace nnm::test
