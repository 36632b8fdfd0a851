// The campaign's checks can fail: each is fed a clean output (it passes) and a doctored one (two vehicles
// too close, a vehicle outside the domain or in an obstacle, a served event with no vehicle near, an
// unserved event without a reason, a second run that differs, a mission that did not end).
#include <gtest/gtest.h>

#include <string>

#include "invariants.hpp"
#include "scenario/load_scenario.hpp"

using namespace ef;
using namespace ef::campaign;

namespace {

const char* kScenario = R"(version: 1
domain:
  bounds: [[0, 4], [0, 4]]
  cells: [20, 20]
  obstacles:
    - {min: [2, 2], max: [3, 3]}
demand:
  - {uavs: 1, rate: 0.1, density: uniform}
  - {uavs: 2, rate: 0.1, density: uniform}
fleet:
  vehicles:
    - {id: uav1, start: [0.25, 0.25]}
    - {id: uav2, start: [1.75, 0.25]}
    - {id: uav3, start: [0.5, 2.5]}
failures:
  - {vehicle: uav3, time: 5.0}
duration: 10
)";

Scenario scenario() { return parse_scenario(kScenario, "invariants_test.yaml", "."); }

// Three vehicles hovering apart from t = 0 to 10 s; uav3 fails at 5 s. Event 0 (m = 2) at [1, 1] is
// served at t = 3 s by uav1 and uav2, which sit on its ring then; event 1 (m = 1) is still open at the end.
MissionOutput clean() {
  MissionOutput out;
  for (int k = 0; k <= 500; ++k) {
    const double t = k * 0.02;
    const bool at_event = t >= 2.5 && t <= 4.0;
    out.trajectory.push_back({t, 0, at_event ? Vec3(0.75, 1.0, 1.0) : Vec3(0.25, 0.25, 1.0)});
    out.trajectory.push_back({t, 1, at_event ? Vec3(1.25, 1.0, 1.0) : Vec3(1.75, 0.25, 1.0)});
    out.trajectory.push_back({t, 2, Vec3(0.5, 2.5, t < 5.0 ? 1.0 : 0.05)});
  }
  sim::EventView e0;
  e0.id = 0;
  e0.time = 1.0;
  e0.position = Vec3(1.0, 1.0, 0.0);
  e0.uavs = 2;
  e0.vehicles = {"uav1", "uav2"};
  e0.served = e0.done = true;
  e0.waiting_time = 2.0;
  e0.source = "scripted";
  sim::EventView e1;
  e1.id = 1;
  e1.time = 9.0;
  e1.position = Vec3(3.5, 3.5, 0.0);
  e1.uavs = 1;
  e1.done = true;
  e1.reason = "the mission ended before its UAVs arrived";
  e1.source = "poisson";
  out.events = {e0, e1};
  out.metrics.generated = 2;
  out.metrics.served = 1;
  out.metrics.unserved = 1;
  out.metrics.mean_waiting_time = 2.0;
  out.finished = true;
  out.end_time = 10.0;
  out.wall_seconds = 0.5;
  return out;
}

bool broke(const std::vector<Violation>& v, const std::string& invariant) {
  for (const auto& x : v)
    if (x.invariant == invariant) return true;
  return false;
}

}  // namespace

TEST(Invariants, CleanOutputPassesEveryCheck) {
  const Scenario sc = scenario();
  const MissionOutput out = clean();
  EXPECT_TRUE(check_accounting(sc, out).empty());
  EXPECT_TRUE(check_arrivals(sc, out).empty());
  EXPECT_TRUE(check_separation(sc, out).empty());
  EXPECT_TRUE(check_bounds(sc, out).empty());
  EXPECT_TRUE(check_liveness(sc, out, 60.0).empty());
  EXPECT_TRUE(check_same(out, clean()).empty());
}

TEST(Invariants, TwoVehiclesTooCloseFail) {
  const Scenario sc = scenario();
  MissionOutput out = clean();
  out.trajectory[3 * 100 + 1].position = Vec3(0.45, 0.25, 1.0);  // uav2 0.2 m from uav1 at t = 2 s
  const auto v = check_separation(sc, out);
  ASSERT_TRUE(broke(v, "separation"));
  EXPECT_NE(v[0].detail.find("uav1 and uav2"), std::string::npos) << v[0].detail;
  EXPECT_NE(v[0].detail.find("t = 2.00"), std::string::npos) << v[0].detail;
  EXPECT_EQ(closest_pair(sc, out).violations, 1);
}

TEST(Invariants, AFailedVehicleIsNotCountedAfterItsFailure) {
  const Scenario sc = scenario();
  MissionOutput out = clean();
  // uav1 passes over the landed uav3 after its failure at 5 s: not a violation; before it, one.
  out.trajectory[3 * 400].position = Vec3(0.5, 2.5, 0.3);
  EXPECT_TRUE(check_separation(sc, out).empty());
  out.trajectory[3 * 200].position = Vec3(0.5, 2.3, 1.0);
  EXPECT_TRUE(broke(check_separation(sc, out), "separation"));
}

TEST(Invariants, AVehicleOutsideTheDomainFails) {
  const Scenario sc = scenario();
  MissionOutput out = clean();
  out.trajectory[3 * 50].position = Vec3(-0.01, 0.25, 1.0);
  EXPECT_TRUE(broke(check_bounds(sc, out), "bounds"));
  out = clean();
  out.trajectory[3 * 50 + 1].position = Vec3(1.75, 4.02, 1.0);
  EXPECT_TRUE(broke(check_bounds(sc, out), "bounds"));
}

TEST(Invariants, AVehicleInsideAnObstacleFails) {
  const Scenario sc = scenario();
  MissionOutput out = clean();
  out.trajectory[3 * 50].position = Vec3(2.05, 2.5, 1.0);
  const auto v = check_bounds(sc, out);
  ASSERT_TRUE(broke(v, "obstacle"));
  EXPECT_NE(v[0].detail.find("0.0500 m inside"), std::string::npos) << v[0].detail;
  out = clean();
  out.trajectory[3 * 50].position = Vec3(2.0, 2.5, 1.0);  // on the face: not inside
  EXPECT_TRUE(check_bounds(sc, out).empty());
}

TEST(Invariants, AServedEventWithNoVehicleNearFails) {
  const Scenario sc = scenario();
  MissionOutput out = clean();
  out.events[0].waiting_time = 0.5;  // "served" at 1.5 s, when both vehicles are still at their starts
  EXPECT_TRUE(broke(check_arrivals(sc, out), "arrival"));
  out = clean();
  out.events[0].vehicles = {"uav1", "uav3"};  // one of the two named is far away
  EXPECT_TRUE(broke(check_arrivals(sc, out), "arrival"));
  out = clean();
  out.events[0].vehicles = {"uav1", "uav1"};  // one vehicle counted twice is still one
  EXPECT_TRUE(broke(check_arrivals(sc, out), "arrival"));
}

TEST(Invariants, BrokenAccountingFails) {
  const Scenario sc = scenario();
  MissionOutput out = clean();
  out.events[1].reason.clear();
  EXPECT_TRUE(broke(check_accounting(sc, out), "accounting"));
  out = clean();
  out.events[1].done = false;  // open after the end: generated != served + unserved
  EXPECT_TRUE(broke(check_accounting(sc, out), "accounting"));
  out = clean();
  out.metrics.served = 2;
  EXPECT_TRUE(broke(check_accounting(sc, out), "accounting"));
  out = clean();
  out.events[1].rejected = true;
  out.events[1].reason = "impossible";  // a free point, m = 1 of 2 vehicles that never fail
  EXPECT_TRUE(broke(check_accounting(sc, out), "rejected-without-cause"));
  out = clean();
  out.events[1].reason = "no room";  // open at the end, but the reason does not say so
  EXPECT_TRUE(broke(check_accounting(sc, out), "accounting"));
}

TEST(Invariants, AMissionThatDoesNotEndFails) {
  const Scenario sc = scenario();
  MissionOutput out = clean();
  out.finished = false;
  EXPECT_TRUE(broke(check_liveness(sc, out, 60.0), "liveness"));
  out = clean();
  out.wall_seconds = 61.0;
  EXPECT_TRUE(broke(check_liveness(sc, out, 60.0), "liveness"));
}

TEST(Invariants, TwoRunsThatDifferFail) {
  MissionOutput a = clean(), b = clean();
  b.events[0].waiting_time = 2.0 + 1e-12;
  EXPECT_TRUE(broke(check_same(a, b), "determinism"));
  b = clean();
  b.trajectory[7].position[0] += 1e-15;
  EXPECT_TRUE(broke(check_same(a, b), "determinism"));
  b = clean();
  b.metrics.distance_flown = 1.0;
  EXPECT_TRUE(broke(check_same(a, b), "determinism"));
}

TEST(Invariants, FirstComeFirstServedCountsInversions) {
  const Scenario sc = scenario();
  MissionOutput out = clean();
  sim::EventView later = out.events[0];
  later.id = 2;
  later.time = 1.5;
  later.position = Vec3(1.0, 3.0, 0.0);  // far from event 0: event 0 crowds nothing
  later.waiting_time = 0.5;              // served at 2 s, before event 0 (3 s)
  out.events.push_back(later);
  const auto r = fcfs(sc, out);
  EXPECT_EQ(r.pairs, 1);
  EXPECT_EQ(r.inversions, 1);
  out.events[2].waiting_time = 2.0;  // served at 3.5 s: in order
  EXPECT_EQ(fcfs(sc, out).inversions, 0);
}
