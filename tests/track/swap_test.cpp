// Antipodal swaps with full dynamics (issue 3): N UAVs on a circle fly straight to the opposite side
// through the whole Individual System (path follower, avoidance, flight stack, quadcopter model). The
// separation is checked on the flown positions at every 1 ms step, centre to centre in 3-D.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "core/scenario.hpp"
#include "sim/tracking.hpp"

namespace ef {
namespace {

constexpr double kRadius = 2.0;
constexpr double kAltitude = 1.0;

Scenario swap_scenario(int n, double turn) {
  Scenario scenario;
  scenario.source = "antipodal swap";
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n + turn;
    const Vec3 start(kRadius * std::cos(a), kRadius * std::sin(a), kAltitude);
    PathSpec path;
    path.vehicle = std::string("uav") += std::to_string(i);
    path.polyline = {start, Vec3(-start.x(), -start.y(), kAltitude)};
    scenario.paths.push_back(path);
  }
  return scenario;
}

struct Swap {
  sim::TrackResult result;
  double straight_line_time = 0.0;
  bool all_completed = false;
};

// `turn`: the start circle's rotation (rad).
Swap fly(int n, double limit_factor, bool avoidance = true, double turn = 0.0) {
  Swap swap;
  const Scenario scenario = swap_scenario(n, turn);
  swap.straight_line_time = 2.0 * kRadius / scenario.vehicle.max_speed;
  sim::TrackOptions options;
  options.avoidance = avoidance;
  options.time_limit = limit_factor * swap.straight_line_time;
  swap.result = sim::simulate_track(scenario, options);
  swap.all_completed = true;
  for (const auto& v : swap.result.vehicles) swap.all_completed = swap.all_completed && v.completed;
  std::printf("[ swap n=%d turn %.2f ] min separation %.3f m, %d samples below, %s at %.2f s (3x straight line %.1f s)\n", n, turn,
              swap.result.min_separation, swap.result.separation_violations,
              swap.all_completed ? "all at their goals" : "NOT all at their goals", swap.result.duration,
              3.0 * swap.straight_line_time);
  return swap;
}

TEST(AntipodalSwapFullDynamics, HeadOnPairCollidesWithoutAvoidance) {
  const Swap swap = fly(2, 3.0, false);
  EXPECT_LT(swap.result.min_separation, 0.5);
  EXPECT_GT(swap.result.separation_violations, 0);
}

class SwapWithinThreeTimes : public ::testing::TestWithParam<int> {};

TEST_P(SwapWithinThreeTimes, KeepsSeparationAndArrives) {
  const Swap swap = fly(GetParam(), 3.0);
  RecordProperty("min_separation", std::to_string(swap.result.min_separation));
  EXPECT_GE(swap.result.min_separation, 0.5);
  EXPECT_EQ(swap.result.separation_violations, 0);
  EXPECT_TRUE(swap.all_completed);
}

INSTANTIATE_TEST_SUITE_P(Fleet, SwapWithinThreeTimes, ::testing::Values(2, 4, 8, 16));

class CrowdSwap : public ::testing::TestWithParam<int> {};

// The same crowds with the start circle turned by a fraction of the spacing: the 3x bound must not
// depend on the exact symmetric start.
TEST_P(CrowdSwap, TurnedStartKeepsSeparationAndArrivesWithinThreeTimes) {
  const Swap swap = fly(GetParam(), 3.0, true, 0.2);
  EXPECT_GE(swap.result.min_separation, 0.5);
  EXPECT_EQ(swap.result.separation_violations, 0);
  EXPECT_TRUE(swap.all_completed);
}

INSTANTIATE_TEST_SUITE_P(Fleet, CrowdSwap, ::testing::Values(8, 16));

}  // namespace
}  // namespace ef
