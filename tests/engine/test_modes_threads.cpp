// compute_modes runs at most request.threads threads (the server's share of the cores per job): counted as the
// distinct threads its callbacks are called from.
#include <gtest/gtest.h>

#include <mutex>
#include <set>
#include <thread>

#include "engine/modes/modes.hpp"
#include "support/fixtures.hpp"

namespace nnm {
namespace {

std::set<std::thread::id> callback_threads(int threads) {
  const Robot robot = load_robot(test::david_dir() / "david_arm.json");
  ModesRequest request;
  request.setup.sigma_rad = robot.preset("candidate 1").sigma_rad;
  request.setup.q_eq_rad = robot.preset("candidate 1").q_eq_rad;
  request.max_points = 3;  // four generators of three points each: enough work for four threads
  request.threads = threads;
  std::set<std::thread::id> seen;
  ModesCallbacks callbacks;
  callbacks.on_point = [&](int, const GeneratorPoint&) { seen.insert(std::this_thread::get_id()); };
  const ModesResult result = compute_modes(robot, request, callbacks);
  EXPECT_EQ(result.points, 12);
  return seen;
}

TEST(ModesThreads, OneThreadIsTheCallersOwn) {
  const std::set<std::thread::id> seen = callback_threads(1);
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(*seen.begin(), std::this_thread::get_id());
}

TEST(ModesThreads, NeverMoreThreadsThanAsked) {
  EXPECT_LE(callback_threads(2).size(), 2u);
  EXPECT_LE(callback_threads(3).size(), 3u);
}

}  // namespace
}  // namespace nnm
