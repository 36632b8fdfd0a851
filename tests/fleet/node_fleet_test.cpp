// The distributed fleet's logic without a transport (sim/node_fleet.hpp): one VehicleNode per UAV, each
// with its own planner and its own collision avoidance from the others' messages, must fly the mission of
// the in-process fleet (sim/local_fleet.hpp: one batched filter, the physics four at a time) bit for bit:
// the same events, the same waits, the same trajectory to the last digit. That is what makes `eventfleet
// fleet` (one process per UAV over DDS, which carries these very messages) the mission of `run`.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "scenario/load_scenario.hpp"
#include "sim/mission.hpp"
#include "sim/node_fleet.hpp"

using namespace ef;

namespace {

// The Debug build under ASan flies about fifty times slower: shorter missions there, long enough for their
// events and failures.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
double seconds(double release, double sanitized) { return kSanitized ? sanitized : release; }

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_same_mission(const std::string& file, double duration) {
  SCOPED_TRACE(file);
  const auto sc = load_scenario(std::string(EVENTFLEET_SOURCE_DIR) + "/" + file);
  sim::MissionOptions options;
  options.record_flights = true;
  options.duration = duration;
  sim::Mission local(sc, options);
  sim::Mission nodes(sc, options, sim::node_fleet(sc));
  // In steps that end inside control periods too (advance() may stop anywhere).
  while (!local.finished() || !nodes.finished()) {
    local.advance(0.735);
    nodes.advance(0.735);
    ASSERT_EQ(local.time(), nodes.time());
  }
  const auto a = local.metrics(), b = nodes.metrics();
  EXPECT_GT(a.generated, 0);
  EXPECT_EQ(a.generated, b.generated);
  EXPECT_EQ(a.served, b.served);
  EXPECT_EQ(a.unserved, b.unserved);
  EXPECT_TRUE(same_bits(a.mean_waiting_time, b.mean_waiting_time)) << a.mean_waiting_time << " vs " << b.mean_waiting_time;
  EXPECT_TRUE(same_bits(a.min_separation_1khz, b.min_separation_1khz));
  EXPECT_EQ(a.separation_steps_below, b.separation_steps_below);
  EXPECT_TRUE(same_bits(a.distance_flown, b.distance_flown));
  EXPECT_EQ(a.stalls, b.stalls);
  EXPECT_EQ(a.planning_failures, b.planning_failures);
  EXPECT_EQ(a.supervisor_holds, b.supervisor_holds);
  EXPECT_EQ(a.supervisor_landings, b.supervisor_landings);
  EXPECT_EQ(a.supervisor_cuts, b.supervisor_cuts);
  EXPECT_EQ(a.degraded_uavs, b.degraded_uavs);
  const auto ea = local.events(), eb = nodes.events();
  ASSERT_EQ(ea.size(), eb.size());
  for (std::size_t k = 0; k < ea.size(); ++k) {
    EXPECT_EQ(ea[k].vehicles, eb[k].vehicles) << "event " << k;
    EXPECT_EQ(ea[k].waiting_time.has_value(), eb[k].waiting_time.has_value()) << "event " << k;
    if (ea[k].waiting_time && eb[k].waiting_time) {
      EXPECT_TRUE(same_bits(*ea[k].waiting_time, *eb[k].waiting_time)) << "event " << k;
    }
    EXPECT_EQ(ea[k].reason, eb[k].reason) << "event " << k;
  }
  const auto& ta = local.trajectory();
  const auto& tb = nodes.trajectory();
  ASSERT_EQ(ta.size(), tb.size());
  std::size_t differ = 0;
  for (std::size_t k = 0; k < ta.size(); ++k)
    differ += !(same_bits(ta[k].position.x(), tb[k].position.x()) && same_bits(ta[k].position.y(), tb[k].position.y()) &&
                same_bits(ta[k].position.z(), tb[k].position.z()));
  EXPECT_EQ(differ, 0u) << "of " << ta.size() << " trajectory samples";
  const auto wa = local.wait_breakdown(), wb = nodes.wait_breakdown();
  EXPECT_EQ(wa.events, wb.events);
  EXPECT_TRUE(same_bits(wa.mean.sum(), wb.mean.sum()));
  const auto va = local.vehicles(), vb = nodes.vehicles();
  ASSERT_EQ(va.size(), vb.size());
  for (std::size_t v = 0; v < va.size(); ++v) {
    EXPECT_EQ(va[v].status, vb[v].status) << va[v].id;
    EXPECT_EQ(va[v].path.size(), vb[v].path.size()) << va[v].id;
  }
}

}  // namespace

TEST(NodeFleet, FliesTheMultiUavMissionOfTheLocalFleetBitForBit) { expect_same_mission("scenarios/multi-uav.yaml", seconds(150.0, 40.0)); }

TEST(NodeFleet, FliesAMissionAmongWallsBitForBit) {
  expect_same_mission("scenarios/fleet20-obstacles.yaml", seconds(50.0, 12.0));
}

TEST(NodeFleet, FliesCrowdedEventsBitForBit) { expect_same_mission("tests/scenarios/crowded-four.yaml", seconds(120.0, 30.0)); }

TEST(NodeFleet, FliesFailuresAndSupervisorLandingsBitForBit) {
  expect_same_mission("tests/scenarios/faults/node-fleet-failures.yaml", seconds(150.0, 90.0));
}

TEST(NodeFleet, FliesTurbulenceAndSensingNoiseBitForBit) {
  expect_same_mission("tests/scenarios/faults/multi-uav-turbulence.yaml", seconds(100.0, 30.0));
}
