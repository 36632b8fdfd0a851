// Missions whose events crowd each other (cli.md, "Slots when events crowd each other"): every event is
// served, under every policy, and the flown separation holds. Before the slot rule, the four events of
// crowded-four.yaml deadlocked the fleet under `paper` (1 of 20 events served in 700 s).
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "scenario/load_scenario.hpp"
#include "sim/mission.hpp"

using namespace ef;

namespace {

std::unique_ptr<sim::Mission> run_for(const std::string& file, sim::CoveragePolicy policy, double seconds) {
  const Scenario sc = load_scenario(std::string(EVENTFLEET_SOURCE_DIR) + "/tests/scenarios/" + file);
  sim::MissionOptions options;
  options.policy = policy;
  options.record_trajectory = false;
  options.duration = seconds;
  auto mission = std::make_unique<sim::Mission>(sc, options);
  while (!mission->finished()) mission->advance(1.0);
  return mission;
}

const char* name(sim::CoveragePolicy p) {
  return p == sim::CoveragePolicy::paper ? "paper" : p == sim::CoveragePolicy::lloyd ? "lloyd" : "static";
}

}  // namespace

TEST(Liveness, FourEventsWithinHalfAMetreAreAllServed) {
  for (auto policy : {sim::CoveragePolicy::paper, sim::CoveragePolicy::lloyd, sim::CoveragePolicy::static_}) {
    const auto mission = run_for("crowded-four.yaml", policy, 60.0);
    int crowded = 0;
    for (const auto& e : mission->events()) {
      if (e.time != 15.0) continue;
      ++crowded;
      EXPECT_TRUE(e.served) << name(policy) << ": event " << e.id << " at t = 15 s";
    }
    EXPECT_EQ(crowded, 4) << name(policy);
    EXPECT_EQ(mission->metrics().separation_violations, 0) << name(policy);
  }
}

TEST(Liveness, TwoOverlappingRingsAreBothServed) {
  const auto mission = run_for("crowded-pair.yaml", sim::CoveragePolicy::paper, 80.0);
  for (const auto& e : mission->events()) {
    ASSERT_TRUE(e.served) << "event " << e.id;
    EXPECT_LT(*e.waiting_time, 15.0) << "event " << e.id;
  }
  EXPECT_EQ(mission->metrics().separation_violations, 0);
}
