// Issue 12's mission goal: multi-uav in light turbulence with 5 mm position noise serves every event with
// no 1 ms step of any pair below the separation (tests/scenarios/faults/multi-uav-turbulence.yaml). Before
// the rings of a faulted scenario were spaced by the safety distance, 2 of its 19 events were given up.
#include <gtest/gtest.h>

#include <string>

#include "scenario/load_scenario.hpp"
#include "sim/mission.hpp"

using namespace ef;

TEST(FaultMission, MultiUavInLightTurbulenceWithNoiseServesEveryEventAndKeepsTheSeparation) {
  const auto sc = load_scenario(std::string(EVENTFLEET_SOURCE_DIR) + "/tests/scenarios/faults/multi-uav-turbulence.yaml");
  sim::MissionOptions options;
  options.record_trajectory = false;
  sim::Mission mission(sc, options);
  while (!mission.finished()) mission.advance(10.0);
  const auto m = mission.metrics();
  EXPECT_EQ(m.generated, 19);
  EXPECT_EQ(m.served, m.generated);
  EXPECT_EQ(m.stall_rejections, 0);
  EXPECT_EQ(m.separation_violations, 0);
  EXPECT_EQ(m.separation_steps_below, 0);
  EXPECT_GE(m.min_separation_1khz, 0.5);
}
