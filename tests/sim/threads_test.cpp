// The mission on any number of threads is the same mission, bit for bit (sim/local_fleet.hpp): 32 UAVs
// with turbulence, a gust, position noise and every kind of failure, whose flight stacks step in 1, 2 and
// 3 parts (at least 8 vehicles a part), give the same `run --json` document and the same trajectory
// samples, down to the last bit of every coordinate.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <string>
#include <vector>

#include "scenario/load_scenario.hpp"
#include "core/parallel.hpp"
#include "sim/local_fleet.hpp"
#include "sim/mission.hpp"
#include "sim/run_document.hpp"

using namespace ef;

namespace {

struct Flown {
  std::string document;             // run_document(), as `run --json` prints it
  std::vector<std::uint64_t> bits;  // every trajectory sample: time, vehicle, x, y, z
};

Flown fly(const Scenario& sc, int threads) {
  sim::MissionOptions options;
  options.record_flights = true;  // the document's wait breakdown, as `run` flies it
  options.threads = threads;
  sim::Mission mission(sc, options);
  while (!mission.finished()) mission.advance(5.0);
  Flown out;
  out.document = sim::run_document(mission, "paper", "wait").dump(1);
  for (const auto& s : mission.trajectory()) {
    out.bits.push_back(std::bit_cast<std::uint64_t>(s.time));
    out.bits.push_back(static_cast<std::uint64_t>(s.vehicle));
    for (int d = 0; d < 3; ++d) out.bits.push_back(std::bit_cast<std::uint64_t>(s.position[d]));
  }
  return out;
}

}  // namespace

TEST(MissionThreads, OneTwoAndThreeThreadsFlyTheSameMissionBitForBit) {
  const auto sc = load_scenario(std::string(EVENTFLEET_SOURCE_DIR) + "/tests/scenarios/faults/fleet32-faults.yaml");
  ASSERT_EQ(sc.vehicles.size(), 32u);
  const Flown one = fly(sc, 1);
  // The mission did something worth comparing: events served, faults flown, samples taken.
  const auto doc = nlohmann::json::parse(one.document);
  EXPECT_GT(doc["summary"]["served"].get<int>(), 0);
  const auto& supervisor = doc["summary"]["supervisor"];
  EXPECT_GT(supervisor["holds"].get<int>() + supervisor["degraded"].get<int>(), 0);
  ASSERT_GT(one.bits.size(), 5u * 32u * 50u * 10u);  // 32 UAVs at 50 Hz for at least 10 s
  for (const int threads : {2, 3}) {
    const Flown many = fly(sc, threads);
    EXPECT_EQ(many.document, one.document) << threads << " threads";
    EXPECT_TRUE(many.bits == one.bits) << threads << " threads: the trajectory samples differ";
  }
}

// The default (threads 0): one thread below kPooledFleet UAVs, where the pool's hand-overs cost more than
// they save, every hardware thread from it; a number given is kept.
TEST(MissionThreads, TheDefaultPoolsOnlyLargeFleets) {
  EXPECT_EQ(sim::fleet_threads(0, 1), 1);
  EXPECT_EQ(sim::fleet_threads(0, sim::kPooledFleet - 1), 1);
  EXPECT_EQ(sim::fleet_threads(0, sim::kPooledFleet), hardware_threads());
  EXPECT_EQ(sim::fleet_threads(0, 5000), hardware_threads());
  EXPECT_EQ(sim::fleet_threads(3, 10), 3);
  EXPECT_EQ(sim::fleet_threads(1, 5000), 1);
}
