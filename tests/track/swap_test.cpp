// Antipodal swaps with full dynamics (issues 3 and 11): N UAVs on a circle fly straight to the opposite
// side through the whole Individual System (path follower, avoidance, flight stack, quadcopter model). The
// separation is checked on the flown positions at every 1 ms step, centre to centre in 3-D.
//
// Two sets: the 2 m circle of issue 3 (N = 2, 4, 8, 16, and 8, 16 with the circle turned), and the sweep
// of issue 11, every N = 2..32 on a circle of radius max(2 m, N x 0.9 m / (2 pi)) (neighbours 0.9 m apart
// along the circle once it outgrows 2 m), each also flown with the avoidance off (it must collide).
// Without NDEBUG (the Debug+ASan build) the sweep flies N = 2, 3, 8, 17 only.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/scenario.hpp"
#include "fleet_run.hpp"
#include "known_failures.hpp"
#include "scenario/load_scenario.hpp"
#include "sim/tracking.hpp"
#include "track_yaml.hpp"

namespace ef {
namespace {

constexpr double kRadius = 2.0;
constexpr double kAltitude = 1.0;

Scenario swap_scenario(int n, double turn, double radius = kRadius) {
  Scenario scenario;
  scenario.source = "antipodal swap";
  scenario.name = fmt::format("swap-{}", n);
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n + turn;
    const Vec3 start(radius * std::cos(a), radius * std::sin(a), kAltitude);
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

// ---- The sweep of issue 11: every N = 2..32 ----

constexpr double kSweepSpacing = 0.9;  // m along the circle between neighbours, once the circle is over 2 m

double sweep_radius(int n) { return std::max(kRadius, n * kSweepSpacing / (2.0 * std::numbers::pi)); }

std::vector<int> sweep_sizes() {
#ifdef NDEBUG
  std::vector<int> sizes;
  for (int n = 2; n <= 32; ++n) sizes.push_back(n);
  return sizes;
#else
  return {2, 3, 8, 17};
#endif
}

// The swap as the file `eventfleet track` reads, and the scenario parsed back from it: the test flies
// what the file holds.
std::string sweep_yaml(int n, const std::string& comment = "") {
  const double r = sweep_radius(n);
  return track_tests::track_yaml(swap_scenario(n, 0.0, r),
                                 fmt::format("Antipodal swap, N = {}, radius {:.4f} m (tests/track/swap_test.cpp){}", n, r, comment));
}
Scenario sweep_scenario(int n) { return parse_scenario(sweep_yaml(n), fmt::format("swap-{}.yaml", n), "."); }

// A run as flown and judged for the sweep: 6x the straight-line time, so a late crowd shows how late.
constexpr double kSweepLimitFactor = 6.0;

TEST(AntipodalSwapSweep, ReplayFileFliesTheSameRun) {
  // The written file must reproduce the run of the scenario it was written from, bit for bit.
  const int n = 8;
  const auto direct = track_tests::fly_fleet(swap_scenario(n, 0.0, sweep_radius(n)), true, 3.0);
  const auto replay = track_tests::fly_fleet(sweep_scenario(n), true, 3.0);
  EXPECT_EQ(direct.min_separation, replay.min_separation);
  EXPECT_EQ(direct.duration, replay.duration);
  EXPECT_EQ(direct.arrival_time, replay.arrival_time);
}

TEST(AntipodalSwapSweep, EveryFleetSizeKeepsSeparationAndArrivesWithinThreeTimes) {
  std::string table = "antipodal swaps, full dynamics, separation at every 1 ms step\n"
                      "   N  radius m  min sep m  all arrived s  3x bound s  all at goals s  violation steps\n";
  std::vector<std::string> known, failures;
  int runs = 0;
  for (const int n : sweep_sizes()) {
    const Scenario scenario = sweep_scenario(n);
    const auto run = track_tests::fly_fleet(scenario, true, kSweepLimitFactor);
    ++runs;
    const double last = *std::max_element(run.arrival_time.begin(), run.arrival_time.end());
    const bool never = std::any_of(run.arrival_time.begin(), run.arrival_time.end(), [](double t) { return t < 0.0; });
    table += fmt::format("  {:2d}  {:8.3f}  {:9.4f}  {:>13}  {:10.2f}  {:>14}  {:15d}\n", n, sweep_radius(n), run.min_separation,
                         never ? "never" : fmt::format("{:.2f}", last), run.bound,
                         run.all_at_goals ? fmt::format("{:.2f}", run.duration) : "no", run.violation_steps);
    std::vector<std::pair<std::string, std::string>> broken;
    if (run.min_separation < scenario.vehicle.separation)
      broken.emplace_back("separation", fmt::format("min separation {:.4f} m, {} steps of 1 ms below {} m", run.min_separation,
                                                    run.violation_steps, scenario.vehicle.separation));
    if (run.late > 0) broken.emplace_back("arrival", fmt::format("{} of {} late: {}", run.late, n, run.late_list()));
    for (const auto& [kind, detail] : broken) {
      const std::string file = fmt::format("swap-failure-{}.yaml", n);
      std::ofstream(file) << sweep_yaml(n, "\n" + kind + ": " + detail);
      const std::string line = fmt::format("swap N = {}: {}: {}  [{}]", n, kind, detail, file);
      if (track_tests::is_known("swap", static_cast<std::uint64_t>(n), kind)) {
        known.push_back(line);
      } else {
        failures.push_back(line);
        ADD_FAILURE() << line;
      }
    }
    for (const auto& k : track_tests::known_failures())
      if (k.test == "swap" && k.id == static_cast<std::uint64_t>(n) &&
          std::none_of(broken.begin(), broken.end(), [&](const auto& b) { return b.first == k.kind; }))
        known.push_back(fmt::format("swap N = {}: {} no longer fails: remove it from known_failures.hpp", n, k.kind));
  }
  for (const auto& k : known) table += "  known: " + k + "\n";
  for (const auto& f : failures) table += "  FAILED: " + f + "\n";
  std::fputs(table.c_str(), stdout);
  EXPECT_GT(runs, 0);
}

TEST(AntipodalSwapSweep, EveryFleetSizeCollidesWithoutAvoidance) {
  // The negative control: without the filter every swap, whatever N, breaks the separation (the paths all
  // meet at the centre).
  std::string line = "antipodal swaps, avoidance off: min separation";
  for (const int n : sweep_sizes()) {
    const Scenario scenario = sweep_scenario(n);
    const auto run = track_tests::fly_fleet(scenario, false, 3.0, 100.0);  // 100 Hz samples; min separation at 1 ms
    line += fmt::format(" N={}:{:.3f}", n, run.min_separation);
    EXPECT_LT(run.min_separation, scenario.vehicle.separation) << "N = " << n;
    EXPECT_GT(run.violation_steps, 0) << "N = " << n;  // samples at 100 Hz
  }
  std::puts(line.c_str());
}

}  // namespace
}  // namespace ef
