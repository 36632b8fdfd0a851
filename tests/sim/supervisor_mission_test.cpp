// The supervisor in a mission: a vehicle that its watchdog lands, or whose tumble it cuts, is a failure to
// the Group System. Its event is handed on and served, the separation holds, and a vehicle the watchdog
// landed flies again once its link is back.
#include <gtest/gtest.h>

#include <string>

#include "scenario/load_scenario.hpp"
#include "sim/mission.hpp"

using namespace ef;

namespace {

// Three UAVs; the first event (m = 1, beside uav a) appears at t = 2 s and a is sent to it.
Scenario fault_scenario(const std::string& failure) {
  const std::string text = R"(version: 1
name: supervised
seed: 5
domain: {bounds: [[0, 4], [0, 4]], cells: [40, 40]}
demand:
  - {uavs: 1, rate: 0.01, density: uniform}
  - {uavs: 2, rate: 0.01, density: uniform}
fleet:
  vehicles:
    - {id: a, start: [0.5, 0.5]}
    - {id: b, start: [3.5, 0.5]}
    - {id: c, start: [2.0, 3.5]}
events:
  scripted:
    - {time: 2.0, position: [0.5, 2.0], uavs: 1}
    - {time: 25.0, position: [0.6, 0.6], uavs: 2}
duration: 45
failures:
)" + failure;
  return parse_scenario(text, "supervised.yaml", ".");
}

sim::MissionMetrics fly(const Scenario& sc, std::vector<std::vector<sim::VehicleView>>* views = nullptr) {
  sim::Mission mission(sc, {});
  while (!mission.finished()) {
    mission.advance(0.5);
    if (views) views->push_back(mission.vehicles());
  }
  return mission.metrics();
}

TEST(SupervisorMission, ALostLinkIsHeldLandedHandedOnAndBackInService) {
  std::vector<std::vector<sim::VehicleView>> views;
  const auto m = fly(fault_scenario("  - {vehicle: a, time: 3.0, kind: link, duration: 6.0}\n"), &views);
  EXPECT_EQ(m.generated, 2);
  EXPECT_EQ(m.served, 2);
  EXPECT_EQ(m.supervisor_holds, 1);
  EXPECT_EQ(m.supervisor_landings, 1);
  EXPECT_EQ(m.supervisor_cuts, 0);
  EXPECT_EQ(m.separation_violations, 0);
  EXPECT_GE(m.min_separation_1khz, 0.5);
  // a is failed to the Group System from its landing (t = 5 s, seen by t = 5.5 s) until it is down with
  // its link back (t >= 9 s), then free or at work again.
  bool failed_seen = false, back = false;
  for (std::size_t k = 0; k < views.size(); ++k) {
    const double t = 0.5 * static_cast<double>(k + 1);
    const auto status = views[k][0].status;
    if (t >= 5.5 && t < 9.0) {
      EXPECT_EQ(status, sim::VehicleStatus::failed) << "t = " << t;
    }
    if (status == sim::VehicleStatus::failed) failed_seen = true;
    if (failed_seen && status != sim::VehicleStatus::failed) back = true;
  }
  EXPECT_TRUE(back);
  EXPECT_NEAR(views.back()[0].position.z(), 1.0, 0.05);  // flying again at the altitude
}

TEST(SupervisorMission, ALostRotorIsCutAndItsEventHandedOn) {
  std::vector<std::vector<sim::VehicleView>> views;
  const auto m = fly(fault_scenario("  - {vehicle: a, time: 3.0, kind: rotor, rotor: 2, efficiency: 0}\n"), &views);
  EXPECT_EQ(m.generated, 2);
  EXPECT_EQ(m.served, 2);
  EXPECT_EQ(m.supervisor_cuts, 1);
  EXPECT_EQ(m.supervisor_landings, 0);
  EXPECT_EQ(m.separation_violations, 0);
  EXPECT_GE(m.min_separation_1khz, 0.5);
  // Cut at most 1.2 s after the fault (seen by the next group tick) and never back: a crash.
  for (std::size_t k = 0; k < views.size(); ++k) {
    const double t = 0.5 * static_cast<double>(k + 1);
    if (t >= 4.5) {
      EXPECT_EQ(views[k][0].status, sim::VehicleStatus::failed) << "t = " << t;
    }
  }
  EXPECT_NEAR(views.back()[0].position.z(), 0.0, 1e-9);  // on the ground
}

TEST(SupervisorMission, ADegradedVehicleLandsAndItsEventIsHandedOn) {
  std::vector<std::vector<sim::VehicleView>> views;
  const auto m = fly(fault_scenario("  - {vehicle: a, time: 3.0, kind: rotor, rotor: 3, efficiency: 0.45}\n"), &views);
  EXPECT_EQ(m.served, 2);
  EXPECT_EQ(m.degraded_uavs, 1);
  EXPECT_EQ(m.supervisor_cuts, 0);
  EXPECT_EQ(m.separation_violations, 0);
  EXPECT_EQ(views.back()[0].status, sim::VehicleStatus::failed);
  EXPECT_NEAR(views.back()[0].position.z(), 0.0, 1e-9);
}

// The multi-uav mission with all four kinds of supervisor fault (tests/scenarios/faults/).
TEST(SupervisorMission, MultiUavWithLostLinksARotorAndAWeakRotorServesEveryEvent) {
  const auto sc = load_scenario(std::string(EVENTFLEET_SOURCE_DIR) + "/tests/scenarios/faults/multi-uav-supervisor.yaml");
  const auto m = fly(sc);
  EXPECT_EQ(m.generated, m.served);
  EXPECT_GT(m.generated, 10);
  EXPECT_EQ(m.separation_violations, 0);
  EXPECT_EQ(m.separation_steps_below, 0);
  EXPECT_EQ(m.supervisor_holds, 2);
  EXPECT_EQ(m.supervisor_landings, 2);
  EXPECT_EQ(m.supervisor_cuts, 1);
  EXPECT_EQ(m.degraded_uavs, 1);
}

TEST(SupervisorMission, AFaultFreeMissionLeavesTheSupervisorsQuiet) {
  const auto m = fly(fault_scenario("  - {vehicle: c, time: 40.0}\n"));
  EXPECT_EQ(m.served, 2);
  EXPECT_EQ(m.supervisor_holds + m.supervisor_landings + m.supervisor_cuts + m.degraded_uavs, 0);
}

TEST(SupervisorMission, FailureKindsAreParsedStrictly) {
  auto error_of = [](const std::string& failure) -> std::string {
    try {
      fault_scenario(failure);
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error_of("  - {vehicle: a, time: 1, kind: smoke}\n").find("failures[0].kind"), std::string::npos);
  EXPECT_NE(error_of("  - {vehicle: a, time: 1, duration: 3}\n").find("only a failure of kind link"), std::string::npos);
  EXPECT_NE(error_of("  - {vehicle: a, time: 1, kind: link, efficiency: 0.5}\n").find("only a failure of kind rotor"), std::string::npos);
  EXPECT_NE(error_of("  - {vehicle: a, time: 1, kind: rotor, rotor: 5}\n").find("failures[0].rotor"), std::string::npos);
  EXPECT_NE(error_of("  - {vehicle: a, time: 1, kind: rotor, efficiency: 1}\n").find("failures[0].efficiency"), std::string::npos);
  EXPECT_NE(error_of("  - {vehicle: a, time: 1, kind: link, duration: 0}\n").find("failures[0].duration"), std::string::npos);
  EXPECT_EQ(error_of("  - {vehicle: a, time: 1, kind: link}\n"), "");
}

}  // namespace
