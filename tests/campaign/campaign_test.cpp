// The randomized mission campaign: random missions from seeds (generator.hpp), each run in full with its
// 50 Hz trajectory and judged by the invariants of invariants.hpp. One counterexample is a bug: it prints
// the seed and the invariant, and writes campaign-failure-SEED.yaml in the working directory, which
// `eventfleet run campaign-failure-SEED.yaml` replays.
//
// Sizes (environment):
//   EVENTFLEET_CAMPAIGN_SEEDS  how many seeds (default: 300 in an optimised build, 8 without NDEBUG,
//                              e.g. the Debug+ASan build of scripts/test.sh)
//   EVENTFLEET_CAMPAIGN_FIRST  the first seed (default 1)
//   EVENTFLEET_CAMPAIGN_SIZE   ci (default: 2-5 vehicles, 30-45 s) or long (2-30 vehicles, 30-120 s)
//   EVENTFLEET_CAMPAIGN_WALL   wall-clock budget of one mission, seconds (default 120; 900 without NDEBUG)
// The long campaign (docs/campaign.md), about a day of CPU time:
//   EVENTFLEET_CAMPAIGN_SIZE=long EVENTFLEET_CAMPAIGN_SEEDS=10000 build/release/tests/test_campaign --gtest_filter='Campaign.*'
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "generator.hpp"
#include "invariants.hpp"
#include "known_failures.hpp"
#include "scenario/load_scenario.hpp"
#include "sim/mission.hpp"

using namespace ef;
using namespace ef::campaign;

namespace {

#ifdef NDEBUG
constexpr int kDefaultSeeds = 300;
constexpr double kDefaultWall = 120.0;
#else
constexpr int kDefaultSeeds = 8;
constexpr double kDefaultWall = 900.0;
#endif

double env_number(const char* name, double fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::strtod(v, nullptr) : fallback;
}
std::string env_string(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::string(v) : fallback;
}

MissionOutput run(const Scenario& sc, double wall_budget) {
  sim::MissionOptions options;
  options.record_trajectory = true;
  sim::Mission mission(sc, options);
  const auto t0 = std::chrono::steady_clock::now();
  auto wall = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  // The duration plus one group period is the latest a mission may end; run a little past it, so that a
  // mission that does not end is seen, and stop at the wall budget so that one that hangs is too.
  const double cap = sc.duration.value_or(0.0) + 1.0;
  while (!mission.finished() && mission.time() < cap && wall() < wall_budget) mission.advance(0.5);
  MissionOutput out;
  out.events = mission.events();
  out.metrics = mission.metrics();
  out.trajectory = mission.trajectory();
  out.finished = mission.finished();
  out.end_time = mission.time();
  out.wall_seconds = wall();
  return out;
}

struct Totals {
  int seeds = 0, generated = 0, served = 0, unserved = 0, fcfs_pairs = 0, fcfs_inversions = 0, repeated = 0;
  int stalls = 0, stalls_resolved = 0, stalls_respaced = 0, stalls_sequenced = 0, stalls_yielded = 0, stall_rejections = 0;
  std::map<std::string, int> reasons;
  std::map<std::string, int> broken;  // invariant -> seeds
  std::vector<std::string> failures, known;
  double worst_wait = 0.0;
  std::string worst_wait_at;
  Closest closest;
  std::uint64_t closest_seed = 0;
};

}  // namespace

TEST(Campaign, RandomMissionsKeepEveryInvariant) {
  const int seeds = static_cast<int>(env_number("EVENTFLEET_CAMPAIGN_SEEDS", kDefaultSeeds));
  const auto first = static_cast<std::uint64_t>(env_number("EVENTFLEET_CAMPAIGN_FIRST", 1));
  const std::string size_name = env_string("EVENTFLEET_CAMPAIGN_SIZE", "ci");
  ASSERT_TRUE(size_name == "ci" || size_name == "long") << "EVENTFLEET_CAMPAIGN_SIZE: ci or long, not " << size_name;
  const GeneratorSize size = size_name == "long" ? long_size() : ci_size();
  const double wall_budget = env_number("EVENTFLEET_CAMPAIGN_WALL", kDefaultWall);
  const std::string dump = env_string("EVENTFLEET_CAMPAIGN_DUMP", "");
  const auto t0 = std::chrono::steady_clock::now();

  Totals tot;
  for (std::uint64_t seed = first; seed < first + static_cast<std::uint64_t>(seeds); ++seed) {
    const std::string text = generate_mission(seed, size);
    if (!dump.empty()) {
      // Every seed's scenario, for `eventfleet run` (EVENTFLEET_CAMPAIGN_DUMP=DIR).
      std::ofstream(fmt::format("{}/campaign-{}-{}.yaml", dump, size_name, seed)) << text;
    }
    const std::string file = fmt::format("campaign-failure-{}.yaml", seed);
    std::vector<Violation> broken;
    Scenario sc;
    MissionOutput out;
    try {
      sc = parse_scenario(text, file, ".");
      out = run(sc, wall_budget);
      for (auto&& list : {check_accounting(sc, out), check_arrivals(sc, out), check_separation(sc, out), check_bounds(sc, out),
                          check_liveness(sc, out, wall_budget)})
        broken.insert(broken.end(), list.begin(), list.end());
      if (seed % 3 == 0) {
        ++tot.repeated;
        const auto again = check_same(out, run(sc, wall_budget));
        broken.insert(broken.end(), again.begin(), again.end());
      }
    } catch (const std::exception& e) {
      broken.push_back({"exception", e.what()});
    }
    ++tot.seeds;
    tot.generated += static_cast<int>(out.events.size());
    tot.stalls += out.metrics.stalls;
    tot.stalls_resolved += out.metrics.stalls_resolved;
    tot.stalls_respaced += out.metrics.stalls_respaced;
    tot.stalls_sequenced += out.metrics.stalls_sequenced;
    tot.stalls_yielded += out.metrics.stalls_yielded;
    tot.stall_rejections += out.metrics.stall_rejections;
    for (const auto& e : out.events) {
      if (e.served) {
        ++tot.served;
        if (*e.waiting_time > tot.worst_wait) {
          tot.worst_wait = *e.waiting_time;
          tot.worst_wait_at = fmt::format("seed {}, event {} (m = {}, t = {})", seed, e.id, e.uavs, e.time);
        }
      } else if (e.done) {
        ++tot.unserved;
        ++tot.reasons[e.reason];
      }
    }
    if (!out.trajectory.empty()) {
      const Closest c = closest_pair(sc, out);
      if (c.distance < tot.closest.distance) {
        tot.closest = c;
        tot.closest_seed = seed;
      }
      const FcfsReport f = fcfs(sc, out);
      tot.fcfs_pairs += f.pairs;
      tot.fcfs_inversions += f.inversions;
    }
    if (broken.empty()) continue;

    // A counterexample: keep the scenario, with what broke, where the run was.
    std::string header;
    for (const auto& b : broken) header += fmt::format("# {}: {}\n", b.invariant, b.detail);
    std::ofstream(file) << "# Campaign failure (size " << size_name << ", seed " << seed << "):\n" << header << text;
    std::map<std::string, bool> counted;
    for (const auto& b : broken) {
      const std::string line = fmt::format("seed {} ({}): {}: {}  [{}]", seed, size_name, b.invariant, b.detail, file);
      if (!counted[b.invariant]) ++tot.broken[b.invariant];
      counted[b.invariant] = true;
      if (is_known(size_name, seed, b.invariant)) {
        tot.known.push_back(line);
      } else {
        tot.failures.push_back(line);
        ADD_FAILURE() << line;
      }
    }
  }

  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::string report = fmt::format("campaign ({} size): seeds {}..{} ({} run, {} run twice), {:.1f} s\n", size_name, first,
                                    first + static_cast<std::uint64_t>(seeds) - 1, tot.seeds, tot.repeated, wall);
  report += fmt::format("  events: {} generated, {} served, {} unserved\n", tot.generated, tot.served, tot.unserved);
  for (const auto& [reason, n] : tot.reasons) report += fmt::format("    unserved, '{}': {}\n", reason, n);
  report += fmt::format("  worst waiting time: {:.2f} s ({})\n", tot.worst_wait, tot.worst_wait_at);
  report += fmt::format("  stalls (docs/liveness.md): {} detected, {} of them resolved, {} respacings, {} entries in order, {} gave way by age, {} events given up\n",
                        tot.stalls, tot.stalls_resolved, tot.stalls_respaced, tot.stalls_sequenced, tot.stalls_yielded,
                        tot.stall_rejections);
  report += fmt::format("  closest airborne pair: {:.4f} m (seed {}, vehicles {} and {}, t = {:.2f} s)\n", tot.closest.distance,
                        tot.closest_seed, tot.closest.a, tot.closest.b, tot.closest.time);
  report += fmt::format("  first come, first served (reported only): {} of {} pairs served out of order\n", tot.fcfs_inversions,
                        tot.fcfs_pairs);
  for (const auto& [inv, n] : tot.broken) report += fmt::format("  invariant '{}' broken in {} seeds\n", inv, n);
  for (const auto& k : tot.known) report += "  known: " + k + "\n";
  for (const auto& f : tot.failures) report += "  FAILED: " + f + "\n";
  std::fputs(report.c_str(), stdout);
}

// Every failure the campaign found is kept as a scenario file (tests/campaign/failures/SIZE-SEED.yaml) and
// replayed here through the same invariants; only the triples of known_failures.hpp may still break.
TEST(Campaign, RegressionScenariosKeepEveryInvariant) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(EVENTFLEET_SOURCE_DIR) / "tests" / "campaign" / "failures";
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().extension() == ".yaml") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 10u) << dir;
#ifdef NDEBUG
  const std::size_t every = 1;
#else
  const std::size_t every = 4;  // a sample under the sanitizers
#endif
  for (std::size_t k = 0; k < files.size(); k += every) {
    const std::string stem = files[k].stem().string();  // SIZE-SEED
    const auto dash = stem.find('-');
    ASSERT_NE(dash, std::string::npos) << files[k];
    const std::string size = stem.substr(0, dash);
    const auto seed = static_cast<std::uint64_t>(std::stoull(stem.substr(dash + 1)));
    const Scenario sc = load_scenario(files[k]);
    const MissionOutput out = run(sc, kDefaultWall);
    std::vector<Violation> broken;
    for (auto&& list : {check_accounting(sc, out), check_arrivals(sc, out), check_separation(sc, out), check_bounds(sc, out),
                        check_liveness(sc, out, kDefaultWall)})
      broken.insert(broken.end(), list.begin(), list.end());
    int served = 0;
    for (const auto& e : out.events) served += e.served ? 1 : 0;
    std::printf("[ regression %s ] %d of %zu events served, closest pair %.4f m\n", stem.c_str(), served, out.events.size(),
                out.metrics.min_separation);
    for (const auto& b : broken) {
      if (is_known(size, seed, b.invariant))
        std::printf("  known: %s: %s\n", b.invariant.c_str(), b.detail.c_str());
      else
        ADD_FAILURE() << files[k].filename().string() << ": " << b.invariant << ": " << b.detail;
    }
  }
}
