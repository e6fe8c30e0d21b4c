// The one reader and writer of a request's setup (server/api/setup_json): the writer's degrees read back to the same
// setup, per-joint sigma with q_eq and with theta; a preset reads as its values; the canonical (radian) form.
#include <gtest/gtest.h>

#include "engine/common/errors.hpp"
#include "server/api/setup_json.hpp"
#include "tests/support/david_arm.hpp"
#include "tests/support/test_constants.hpp"

namespace nnm::api {
namespace {

using test::david_arm;
using json = nlohmann::json;

using test::kRad;

// Degrees and back are one division and one multiplication by rounded constants: each value within 4 ulp (the three
// roundings of x * (180 / pi) * (pi / 180), and the constants' own), far below any angle the arm can tell apart.
void expect_same_angles(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  ASSERT_EQ(a.size(), b.size());
  for (Eigen::Index i = 0; i < a.size(); ++i)
    EXPECT_NEAR(a(i), b(i), 4 * std::numeric_limits<double>::epsilon() * std::abs(b(i))) << "entry " << i;
}

void expect_round_trip(const SetupRequest& setup) {
  const SetupRequest back = setup_request_from_json(setup_json(setup, AngleUnit::deg), david_arm());
  expect_same_angles(back.sigma_rad, setup.sigma_rad);
  ASSERT_EQ(back.q_eq_rad.has_value(), setup.q_eq_rad.has_value());
  ASSERT_EQ(back.theta_rad.has_value(), setup.theta_rad.has_value());
  if (setup.q_eq_rad) expect_same_angles(*back.q_eq_rad, *setup.q_eq_rad);
  if (setup.theta_rad) expect_same_angles(*back.theta_rad, *setup.theta_rad);
}

TEST(SetupJson, PerJointSigmaWithQeqRoundTrips) {
  expect_round_trip({kRad * Eigen::Vector4d(3.0, 7.0, 4.0, 6.0), kRad * Eigen::Vector4d(-28.0, 8.0, 2.0, 90.0), {}});
  expect_round_trip({Eigen::Vector4d(0.0123, 0.0456, 0.0789, 0.1), Eigen::Vector4d(-0.41, 0.2, 0.031, 1.4), {}});
}

TEST(SetupJson, PerJointSigmaWithThetaRoundTrips) {
  expect_round_trip({kRad * Eigen::Vector4d(3.0, 7.0, 4.0, 6.0), {}, kRad * Eigen::Vector4d(-27.0, 10.0, 7.0, 81.0)});
  expect_round_trip({Eigen::Vector4d(0.0123, 0.0456, 0.0789, 0.1), {}, Eigen::Vector4d(-0.47, 0.17, 0.12, 1.41)});
}

TEST(SetupJson, WritesEveryKeyWithNullForTheOneNotGiven) {
  const SetupRequest setup{Eigen::Vector4d(0.1, 0.1, 0.1, 0.1), Eigen::Vector4d(-0.4, 0.1, 0.1, 1.3), {}};
  const json rad = setup_json(setup, AngleUnit::rad);
  // The canonical requests' keys, in radians exactly (a cache key must not round).
  EXPECT_EQ(rad, json({{"sigma_rad", {0.1, 0.1, 0.1, 0.1}}, {"q_eq_rad", {-0.4, 0.1, 0.1, 1.3}}, {"theta_rad", nullptr}}));
  const json deg = setup_json(setup, AngleUnit::deg);
  EXPECT_TRUE(deg.contains("sigma_deg") && deg.contains("q_eq_deg"));
  EXPECT_TRUE(deg["theta_deg"].is_null());
}

TEST(SetupJson, APresetReadsAsItsValuesAndSigmaDefaultsToTheModels) {
  const Preset& preset = david_arm().preset("candidate 1");
  const SetupRequest by_name = setup_request_from_json({{"preset", "candidate 1"}}, david_arm());
  EXPECT_EQ(by_name.sigma_rad, preset.sigma_rad);
  EXPECT_EQ(by_name.q_eq_rad, preset.q_eq_rad);
  EXPECT_FALSE(by_name.theta_rad.has_value());
  const SetupRequest defaulted = setup_request_from_json({{"theta_deg", {-27, 10, 7, 81}}}, david_arm());
  EXPECT_EQ(defaulted.sigma_rad, david_arm().sigma_default_rad);
  const SetupRequest shared = setup_request_from_json({{"sigma_deg", 3}, {"q_eq_deg", {-26, 9, 7.5, 79}}}, david_arm());
  EXPECT_EQ(shared.sigma_rad, Eigen::VectorXd::Constant(4, 3 * kRad));
}

TEST(SetupJson, BadBodiesNameTheirField) {
  const auto field_of = [](const json& body) {
    try {
      setup_request_from_json(body, david_arm());
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(field_of(json::object()), "q_eq_deg");
  EXPECT_EQ(field_of({{"q_eq_deg", {0, 0, 0, 0}}, {"theta_deg", {0, 0, 0, 0}}}), "q_eq_deg");
  EXPECT_EQ(field_of({{"preset", "candidate 1"}, {"q_eq_deg", {0, 0, 0, 0}}}), "preset");
  EXPECT_EQ(field_of({{"preset", "candidate 1"}, {"sigma_deg", 3}}), "sigma_deg");
  EXPECT_EQ(field_of({{"preset", "no such"}}), "preset");
  EXPECT_EQ(field_of({{"sigma_deg", {1, 2}}, {"q_eq_deg", {0, 0, 0, 0}}}), "sigma_deg");
  EXPECT_EQ(field_of({{"sigma_deg", 90}, {"q_eq_deg", {0, 0, 0, 0}}}), "sigma_deg");  // outside the elements' range
  EXPECT_EQ(field_of({{"theta_deg", {0, 0, 0}}}), "theta_deg");
}

}  // namespace
}  // namespace nnm::api
