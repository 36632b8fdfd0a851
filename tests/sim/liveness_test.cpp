// Missions whose events crowd each other (cli.md, "Slots when events crowd each other"): every event is
// served, under every policy, and the flown separation holds. Before the slot rule, the four events of
// crowded-four.yaml deadlocked the fleet under `paper` (1 of 20 events served in 700 s).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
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

// cli.md: "A mission always ends: at `duration`, or when every event is served or rejected." Without a
// duration, a mission ends once its events are done, and none is closed as "the mission ended": neither
// crowded-pair.yaml nor the campaign's ci-213 (four events by a wall whose UAVs stalled: before the
// resolution's rungs it ran 600 s past its last event and closed them).
TEST(Liveness, AMissionWithoutADurationEndsWhenEveryEventIsDone) {
  for (const std::string file : {"tests/scenarios/crowded-pair.yaml", "tests/campaign/failures/ci-213.yaml"}) {
    Scenario sc = load_scenario(std::string(EVENTFLEET_SOURCE_DIR) + "/" + file);
    sc.duration.reset();
    sim::MissionOptions options;
    options.record_trajectory = false;
    sim::Mission mission(sc, options);
    while (!mission.finished() && mission.time() < 3600.0) mission.advance(1.0);
    ASSERT_TRUE(mission.finished()) << file << ": still running at t = " << mission.time() << " s";
    ASSERT_FALSE(mission.events().empty()) << file;
    double last_done = 0.0;
    for (const auto& e : mission.events()) {
      EXPECT_TRUE(e.served || e.rejected) << file << ": event " << e.id << ": " << e.reason;
      EXPECT_EQ(e.reason.find("the mission ended"), std::string::npos) << file << ": event " << e.id;
      last_done = std::max(last_done, e.served ? e.time + *e.waiting_time : e.time);
    }
    // It ends within the settling allowance after its last event is done, not at a fixed cap. (A rejected
    // event's end is later than its time; the allowance covers the stall reports of the give-up rung.)
    EXPECT_LT(mission.time(), last_done + 61.0 + 40.0) << file;
    std::printf("[ no duration ] %s: ended at t = %.1f s, last event done by %.1f s\n", file.c_str(), mission.time(),
                last_done);
  }
}
