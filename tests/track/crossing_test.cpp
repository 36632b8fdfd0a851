// Random crossings with full dynamics (issue 11): N = 2-20 UAVs fly straight from random starts to random
// goals in the open (crossing_generator.hpp) through sim::simulate_track, what `eventfleet track` runs.
// Goals: no pair closer than the separation at any 1 ms step, and at least 99 % of the UAVs at their goal
// within 3x their straight-line time; with the avoidance off the same fleets must collide. A run that
// breaks a goal prints its seed and N and writes crossing-failure-SEED.yaml in the working directory,
// which `eventfleet track crossing-failure-SEED.yaml` replays (known ones: known_failures.hpp).
//
// Sizes (environment):
//   EVENTFLEET_CROSSING_SEEDS  how many seeds (default: 190 in an optimised build, 10 without NDEBUG,
//                              e.g. the Debug+ASan build of scripts/test.sh); N = 2 + (seed - 1) mod 19
//   EVENTFLEET_CROSSING_FIRST  the first seed (default 1)
// The long size (docs/avoidance.md), 1000 seeds:
//   EVENTFLEET_CROSSING_SEEDS=1000 build/release/tests/test_track --gtest_filter='RandomCrossings.*'
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "crossing_generator.hpp"
#include "fleet_run.hpp"
#include "known_failures.hpp"
#include "scenario/load_scenario.hpp"
#include "track_yaml.hpp"

namespace ef {
namespace {

using track_tests::FleetRun;

#ifdef NDEBUG
constexpr int kDefaultSeeds = 190;
#else
constexpr int kDefaultSeeds = 10;
#endif

constexpr double kLimitFactor = 6.0;  // the run goes on to 6x the longest straight-line time: how late a late UAV is

std::uint64_t env_count(const char* name, std::uint64_t fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::strtoull(v, nullptr, 10) : fallback;
}

struct Seeds {
  std::uint64_t first = 1, count = 0;
};
Seeds seeds() {
  return {env_count("EVENTFLEET_CROSSING_FIRST", 1), env_count("EVENTFLEET_CROSSING_SEEDS", kDefaultSeeds)};
}

std::string crossing_yaml(std::uint64_t seed, const std::string& comment = "") {
  return track_tests::track_yaml(track_tests::crossing_scenario(seed),
                                 fmt::format("Random crossing, seed {}, N = {}, square {:.3f} m (tests/track/crossing_generator.hpp){}",
                                             seed, track_tests::crossing_fleet_size(seed),
                                             track_tests::crossing_side(track_tests::crossing_fleet_size(seed)), comment));
}
Scenario parsed_crossing(std::uint64_t seed) {
  return parse_scenario(crossing_yaml(seed), fmt::format("crossing-seed-{}.yaml", seed), ".");
}

struct Band {
  int lo, hi;
  std::vector<double> min_separation;
  int uavs = 0, late = 0, runs = 0, collided = 0;
};
std::vector<Band> bands() { return {{2, 5, {}}, {6, 10, {}}, {11, 15, {}}, {16, 20, {}}, {2, 20, {}}}; }

std::string separation_summary(const std::vector<double>& values) {
  if (values.empty()) return "no runs";
  return fmt::format("min {:.4f} m, 1st percentile {:.4f} m, median {:.4f} m", track_tests::nearest_rank(values, 0.0),
                     track_tests::nearest_rank(values, 0.01), track_tests::nearest_rank(values, 0.5));
}

TEST(RandomCrossings, ReplayFileFliesTheSameRun) {
  // What the test flies is the parsed file; the file must also fly what the generator made.
  const std::uint64_t seed = 19;  // N = 20
  const auto direct = track_tests::fly_fleet(track_tests::crossing_scenario(seed), true, 3.0);
  const auto replay = track_tests::fly_fleet(parsed_crossing(seed), true, 3.0);
  EXPECT_EQ(direct.vehicles, 20);
  EXPECT_EQ(direct.min_separation, replay.min_separation);
  EXPECT_EQ(direct.duration, replay.duration);
  EXPECT_EQ(direct.arrival_time, replay.arrival_time);
}

// The failures these tests found, kept as scenarios (tests/track/crossings/, `eventfleet track FILE`
// replays each, named crossing-SEED-KIND or swap-N-KIND): every one keeps the separation at every 1 ms
// step, and brings every UAV to its goal within 3x its straight-line time unless its late arrival is a
// known failure (known_failures.hpp).
TEST(RandomCrossings, RegressionScenariosKeepSeparationAndArrive) {
  const std::filesystem::path dir = std::filesystem::path(EVENTFLEET_SOURCE_DIR) / "tests" / "track" / "crossings";
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().extension() == ".yaml") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 3u) << dir;
  for (const auto& file : files) {
    const FleetRun run = track_tests::fly_fleet(load_scenario(file), true, kLimitFactor);
    std::printf("[ regression %s ] %d UAVs, min separation %.4f m, %d late\n", file.filename().c_str(), run.vehicles,
                run.min_separation, run.late);
    EXPECT_GE(run.min_separation, 0.5) << file;
    EXPECT_EQ(run.violation_steps, 0) << file;
    unsigned long long id = 0;
    char kind[32] = {};
    const bool named = std::sscanf(file.stem().c_str(), "crossing-%llu-%31s", &id, kind) == 2;
    if (named && track_tests::is_known("crossing", id, kind) && std::string_view(kind) == "arrival") {
      std::printf("  known: %s%s\n", run.late > 0 ? run.late_list().c_str() : "no longer late: ",
                  run.late > 0 ? "" : "remove it from known_failures.hpp");
    } else {
      EXPECT_EQ(run.late, 0) << file << ": " << run.late_list();
    }
  }
}

TEST(RandomCrossings, GeneratorKeepsItsSpacingAndLengths) {
  for (std::uint64_t seed = 1; seed <= 95; ++seed) {
    const Scenario sc = track_tests::crossing_scenario(seed);
    const int n = track_tests::crossing_fleet_size(seed);
    const double side = track_tests::crossing_side(n);
    ASSERT_EQ(static_cast<int>(sc.paths.size()), n) << "seed " << seed;
    for (int i = 0; i < n; ++i) {
      const auto& a = sc.paths[static_cast<std::size_t>(i)].polyline;
      ASSERT_EQ(a.size(), 2u);
      EXPECT_GE((a[1] - a[0]).norm(), side / 2) << "seed " << seed << ", uav" << i;
      for (const Vec3& p : a) {
        EXPECT_TRUE(p.x() >= 0 && p.x() <= side && p.y() >= 0 && p.y() <= side && p.z() == 1.0) << "seed " << seed;
      }
      for (int j = 0; j < i; ++j) {
        const auto& b = sc.paths[static_cast<std::size_t>(j)].polyline;
        EXPECT_GE((a[0] - b[0]).norm(), sc.vehicle.separation + 0.1) << "starts, seed " << seed << ", uav" << i << ", uav" << j;
        EXPECT_GE((a[1] - b[1]).norm(), sc.vehicle.separation + 0.1) << "goals, seed " << seed << ", uav" << i << ", uav" << j;
      }
    }
  }
}

TEST(RandomCrossings, KeepSeparationAndArriveWithinThreeTimes) {
  const Seeds s = seeds();
  std::vector<Band> by_n = bands();
  std::vector<std::string> known, failures;
  double worst_ratio = 0.0;
  std::string worst_ratio_at;
  double closest = 1e9;
  std::string closest_at;
  for (std::uint64_t seed = s.first; seed < s.first + s.count; ++seed) {
    const int n = track_tests::crossing_fleet_size(seed);
    const Scenario scenario = parsed_crossing(seed);
    const FleetRun run = track_tests::fly_fleet(scenario, true, kLimitFactor);
    for (auto& band : by_n)
      if (n >= band.lo && n <= band.hi) {
        band.min_separation.push_back(run.min_separation);
        ++band.runs;
        band.uavs += n;
        band.late += run.late;
      }
    if (run.min_separation < closest) {
      closest = run.min_separation;
      closest_at = fmt::format("seed {}, N = {}", seed, n);
    }
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const double ratio = run.arrival_time[k] < 0.0 ? 1e9 : run.arrival_time[k] / run.straight_line_time[k];
      if (ratio > worst_ratio) {
        worst_ratio = ratio;
        worst_ratio_at = fmt::format("seed {}, N = {}, {}", seed, n, run.ids[k]);
      }
    }
    std::vector<std::pair<std::string, std::string>> broken;
    if (run.min_separation < scenario.vehicle.separation)
      broken.emplace_back("separation", fmt::format("min separation {:.4f} m, {} steps of 1 ms below {} m", run.min_separation,
                                                    run.violation_steps, scenario.vehicle.separation));
    if (run.late > 0) broken.emplace_back("arrival", fmt::format("{} of {} late: {}", run.late, n, run.late_list()));
    for (const auto& [kind, detail] : broken) {
      const std::string file = fmt::format("crossing-failure-{}.yaml", seed);
      std::ofstream(file) << crossing_yaml(seed, "\n" + kind + ": " + detail);
      const std::string line = fmt::format("crossing seed {} (N = {}): {}: {}  [{}]", seed, n, kind, detail, file);
      if (track_tests::is_known("crossing", seed, kind)) {
        known.push_back(line);
      } else {
        failures.push_back(line);
        ADD_FAILURE() << line;
      }
    }
    for (const auto& k : track_tests::known_failures())
      if (k.test == "crossing" && k.id == seed &&
          std::none_of(broken.begin(), broken.end(), [&](const auto& b) { return b.first == k.kind; }))
        known.push_back(fmt::format("crossing seed {}: {} no longer fails: remove it from known_failures.hpp", seed, k.kind));
  }
  const Band& all = by_n.back();
  std::string report = fmt::format("random crossings, full dynamics: seeds {}..{} ({} runs)\n", s.first, s.first + s.count - 1, all.runs);
  for (const auto& band : by_n)
    report += fmt::format("  N {:2d}-{:2d}: {:4d} runs, per-run min separation: {}; {} of {} UAVs late ({:.2f} %)\n", band.lo,
                          band.hi, band.runs, separation_summary(band.min_separation), band.late, band.uavs,
                          band.uavs ? 100.0 * band.late / band.uavs : 0.0);
  report += fmt::format("  closest run: {:.4f} m ({}); latest arrival: {} of the straight-line time ({})\n", closest, closest_at,
                        worst_ratio >= 1e9 ? std::string("never") : fmt::format("{:.2f}x", worst_ratio), worst_ratio_at);
  for (const auto& k : known) report += "  known: " + k + "\n";
  for (const auto& f : failures) report += "  FAILED: " + f + "\n";
  std::fputs(report.c_str(), stdout);
  ASSERT_GT(all.runs, 0);
  EXPECT_GE(all.uavs - all.late, 0.99 * all.uavs) << all.late << " of " << all.uavs << " UAVs late";
}

TEST(RandomCrossings, CollideWithoutAvoidance) {
  // The negative control: the same fleets without the filter. The paths cross by chance, so not every
  // run must collide (two or three UAVs often miss each other); three quarters must, and nine in ten of
  // those with 6 or more UAVs.
  const Seeds s = seeds();
  std::vector<Band> by_n = bands();
  for (std::uint64_t seed = s.first; seed < s.first + s.count; ++seed) {
    const int n = track_tests::crossing_fleet_size(seed);
    const Scenario scenario = parsed_crossing(seed);
    // Only the minimum separation counts here (over every 1 ms step at any sample rate): 100 Hz samples.
    const FleetRun run = track_tests::fly_fleet(scenario, false, 3.0, 100.0);
    for (auto& band : by_n)
      if (n >= band.lo && n <= band.hi) {
        band.min_separation.push_back(run.min_separation);
        ++band.runs;
        if (run.min_separation < scenario.vehicle.separation) ++band.collided;
      }
  }
  std::string report = fmt::format("random crossings, avoidance off: seeds {}..{}\n", s.first, s.first + s.count - 1);
  for (const auto& band : by_n)
    report += fmt::format("  N {:2d}-{:2d}: {} of {} runs collide; per-run min separation: {}\n", band.lo, band.hi, band.collided,
                          band.runs, separation_summary(band.min_separation));
  std::fputs(report.c_str(), stdout);
  const Band& all = by_n.back();
  ASSERT_GT(all.runs, 0);
  // Seeds 1-1000: 92.7 % of all runs, 66.5 % with N = 2-5, 99.2 % with N = 6-10, all with N >= 11.
  EXPECT_GE(all.collided, 0.75 * all.runs) << all.collided << " of " << all.runs << " runs collide";
  for (const auto& band : by_n) {
    if (band.lo >= 6 && band.runs > 0) {
      EXPECT_GE(band.collided, 0.9 * band.runs) << "N " << band.lo << "-" << band.hi;
    }
  }
}

}  // namespace
}  // namespace ef
