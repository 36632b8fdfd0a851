// The Group System alone, with no simulator: vehicle states are typed in, arrivals reported by hand, and
// every decision is checked against an independent reference (brute-force nearest UAVs, the slot ring's
// chord formula, the waiting time from the report's time).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/frame.hpp"
#include "scenario/load_scenario.hpp"
#include "group/dispatch/slots.hpp"
#include "group/group_system.hpp"

using namespace ef;
using namespace ef::group;

namespace {

const char* kScenario = R"(version: 1
name: group-alone
seed: 4
domain: {bounds: [[0, 10], [0, 10]], cells: [40, 40], altitude: 1.0}
demand:
  - {uavs: 1, rate: 0.01, density: uniform}
  - {uavs: 2, rate: 0.01, density: uniform}
fleet:
  vehicles:
    - {id: a, start: [1, 1]}
    - {id: b, start: [9, 1]}
    - {id: c, start: [1, 9]}
    - {id: d, start: [9, 9]}
vehicle: {separation: 0.5, max_speed: 1.0}
service_time: 5.0
)";

Scenario scenario() { return parse_scenario(kScenario, "group-alone.yaml", "."); }

std::vector<VehicleState> states_at(const std::vector<Vec3>& flight_positions) {
  std::vector<VehicleState> out(flight_positions.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i].vehicle = static_cast<int>(i);
    out[i].position = flight_positions[i];
  }
  return out;
}

}  // namespace

TEST(GroupSystem, StartSendsOneCoverageGoalPerVehicleInsideTheDomainAndApart) {
  const Scenario sc = scenario();
  GroupSystem group(sc, GroupOptions{});
  std::vector<Vec3> starts;
  for (const auto& v : sc.vehicles) starts.push_back(to_flight(sc, v.start));
  const auto out = group.start(states_at(starts));
  ASSERT_EQ(out.goals.size(), sc.vehicles.size());
  std::vector<int> seen;
  for (const Goal& g : out.goals) {
    EXPECT_EQ(g.kind, Goal::Kind::coverage);
    EXPECT_TRUE(sc.is_free(to_domain(sc, g.position))) << g.position.transpose();
    EXPECT_DOUBLE_EQ(g.position.z(), sc.domain.altitude);
    seen.push_back(g.vehicle);
  }
  std::sort(seen.begin(), seen.end());
  EXPECT_EQ(seen, (std::vector<int>{0, 1, 2, 3}));
  for (std::size_t i = 0; i < out.goals.size(); ++i)
    for (std::size_t j = i + 1; j < out.goals.size(); ++j)
      EXPECT_GE((out.goals[i].position - out.goals[j].position).norm(), sc.vehicle.separation);
  EXPECT_GT(group.coverage_bound(), 0.0);
}

TEST(GroupSystem, AnEventGetsItsNearestFreeUavsOnTheRingAndIsServedAtTheLastArrival) {
  const Scenario sc = scenario();
  GroupSystem group(sc, GroupOptions{});
  // The vehicles are held at known points, not where the coverage would send them.
  const std::vector<Vec3> at = {{2, 2, 1}, {8, 2, 1}, {2, 8, 1}, {8, 8, 1}};
  (void)group.start(states_at(at));
  const Vec3 site(7, 3, 0);
  const int id = group.add_event(Event{-1, 10.0, site, 2});
  EXPECT_EQ(id, 0);
  const auto out = group.tick(GroupInput{10.0, states_at(at), {}});
  ASSERT_EQ(out.assignments.size(), 1u);
  const Assignment& a = out.assignments[0];
  // Brute force: the two vehicles nearest the site (open domain: straight distances).
  std::vector<int> order(at.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int i, int j) {
    return (to_domain(sc, at[static_cast<std::size_t>(i)]) - site).norm() <
           (to_domain(sc, at[static_cast<std::size_t>(j)]) - site).norm();
  });
  std::vector<int> got = a.vehicles, want(order.begin(), order.begin() + 2);
  std::sort(got.begin(), got.end());
  std::sort(want.begin(), want.end());
  EXPECT_EQ(got, want);
  // The slots lie on the smallest ring that keeps them a separation apart (cli.md): r = s / (2 sin(pi/2)).
  ASSERT_EQ(a.slots.size(), 2u);
  for (const Vec3& s : a.slots) EXPECT_NEAR((s - site).norm(), sc.vehicle.separation / 2.0, 1e-9);
  EXPECT_NEAR((a.slots[0] - a.slots[1]).norm(), sc.vehicle.separation, 1e-9);
  for (int v : a.vehicles) EXPECT_EQ(group.vehicles()[static_cast<std::size_t>(v)].status, VehicleStatus::assigned);
  // Event goals go out for both; the free ones are re-covered.
  int event_goals = 0;
  for (const Goal& g : out.goals) event_goals += g.kind == Goal::Kind::event && g.event == id ? 1 : 0;
  EXPECT_EQ(event_goals, 2);

  // A report from a vehicle not on the event is ignored; the two real ones serve it.
  const int other = order[3];
  group.report(Arrival{other, id, 11.0, at[static_cast<std::size_t>(other)]});
  EXPECT_EQ(group.vehicles()[static_cast<std::size_t>(other)].status, VehicleStatus::free);
  group.report(Arrival{a.vehicles[0], id, 12.5, to_flight(sc, a.slots[0])});
  group.report(Arrival{a.vehicles[0], id, 12.6, to_flight(sc, a.slots[0])});  // reports repeat while there
  EXPECT_FALSE(group.events()[0].served) << "one vehicle's reports count once";
  EXPECT_EQ(group.vehicles()[static_cast<std::size_t>(a.vehicles[0])].status, VehicleStatus::serving);
  group.report(Arrival{a.vehicles[1], id, 13.25, to_flight(sc, a.slots[1])});
  ASSERT_TRUE(group.events()[0].served);
  EXPECT_DOUBLE_EQ(*group.events()[0].waiting_time, 13.25 - 10.0);
  // Service ends service_time after the last arrival: not before, then both are free again.
  (void)group.tick(GroupInput{18.2, states_at(at), {}});
  EXPECT_FALSE(group.events()[0].done);
  const auto after = group.tick(GroupInput{18.3, states_at(at), {}});
  EXPECT_TRUE(group.events()[0].done);
  for (int v : a.vehicles) {
    EXPECT_EQ(group.vehicles()[static_cast<std::size_t>(v)].status, VehicleStatus::free);
    const bool got_coverage_goal = std::any_of(after.goals.begin(), after.goals.end(), [&](const Goal& g) {
      return g.vehicle == v && g.kind == Goal::Kind::coverage;
    });
    EXPECT_TRUE(got_coverage_goal) << "vehicle " << v;
  }
}

TEST(GroupSystem, AFailedUavsSlotGoesToTheNextNearestFreeUav) {
  const Scenario sc = scenario();
  GroupSystem group(sc, GroupOptions{});
  const std::vector<Vec3> at = {{2, 2, 1}, {8, 2, 1}, {2, 8, 1}, {8, 8, 1}};
  (void)group.start(states_at(at));
  const int id = group.add_event(Event{-1, 1.0, Vec3(7, 2.5, 0), 1});
  const auto first = group.tick(GroupInput{1.0, states_at(at), {}});
  ASSERT_EQ(first.assignments.size(), 1u);
  EXPECT_EQ(first.assignments[0].vehicles, std::vector<int>{1});
  EXPECT_TRUE(group.set_failed(1, true));
  EXPECT_FALSE(group.set_failed(1, true)) << "a second failure changes nothing";
  EXPECT_EQ(group.active_count(), 3);
  const auto second = group.tick(GroupInput{1.1, states_at(at), {}});
  ASSERT_EQ(second.assignments.size(), 1u);
  EXPECT_EQ(second.assignments[0].event, id);
  // Brute force: the nearest of the vehicles still in service.
  int nearest = -1;
  for (int v : {0, 2, 3})
    if (nearest < 0 || (at[static_cast<std::size_t>(v)] - Vec3(7, 2.5, 1)).norm() <
                           (at[static_cast<std::size_t>(nearest)] - Vec3(7, 2.5, 1)).norm())
      nearest = v;
  EXPECT_EQ(second.assignments[0].vehicles, std::vector<int>{nearest});
  // The failed vehicle gets no goal, and an event needing the whole fleet is now impossible.
  for (const Goal& g : second.goals) EXPECT_NE(g.vehicle, 1);
  EXPECT_TRUE(group.check(Event{-1, 2.0, Vec3(5, 5, 0), 4}).has_value());
}

TEST(GroupSystem, EventsOutsideTheDomainAreRejectedWithAReason) {
  const Scenario sc = scenario();
  GroupSystem group(sc, GroupOptions{});
  (void)group.start(states_at({{2, 2, 1}, {8, 2, 1}, {2, 8, 1}, {8, 8, 1}}));
  const int id = group.add_event(Event{-1, 0.0, Vec3(11, 5, 0), 1});
  ASSERT_TRUE(group.events()[static_cast<std::size_t>(id)].rejected);
  EXPECT_FALSE(group.events()[static_cast<std::size_t>(id)].reason.empty());
  EXPECT_EQ(group.queued(), 0u);
}

// A stall: an assigned UAV that stays put is reported after the monitor's stall time, and the free UAVs'
// coverage targets are then kept clear of its way (a target-spacing corridor to its slot).
TEST(GroupSystem, AStalledUavIsReportedAndTheFreeUavsClearItsWay) {
  const Scenario sc = scenario();
  GroupOptions options;
  options.target_spacing = 1.0;
  GroupSystem group(sc, options);
  // Vehicle 0 is nearest the event; the free UAVs' targets spread over the domain, one of them in its way.
  std::vector<Vec3> at = {{5.0, 5.0, 1}, {0.5, 0.5, 1}, {9.5, 0.5, 1}, {0.5, 9.5, 1}};
  (void)group.start(states_at(at));
  const Vec3 site(9.5, 9.5, 0);
  const int id = group.add_event(Event{-1, 1.0, site, 1});
  auto corridor_gap = [&]() {
    // The smallest distance from a free UAV's target to the segment from vehicle 0 to the site.
    const Vec3 a = to_domain(sc, at[0]), b = site;
    double gap = 1e9;
    for (std::size_t v = 1; v < at.size(); ++v) {
      const auto& r = group.vehicles()[v];
      if (r.status != VehicleStatus::free || !r.has_cover_target) continue;
      const double s = std::clamp((r.cover_target - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
      gap = std::min(gap, (r.cover_target - (a + s * (b - a))).norm());
    }
    return gap;
  };
  double t = 1.0;
  auto out = group.tick(GroupInput{t, states_at(at), {}});
  ASSERT_EQ(out.assignments.size(), 1u);
  ASSERT_EQ(out.assignments[0].vehicles, std::vector<int>{0}) << "the UAV nearest the site";
  const double before = corridor_gap();
  EXPECT_LT(before, options.target_spacing) << "the geometry must put a free target in the way";
  int ticks_to_stall = 0;
  while (group.stalls().detected == 0 && ticks_to_stall < 200) {
    t += 0.1;
    ++ticks_to_stall;
    (void)group.tick(GroupInput{t, states_at(at), {}});
  }
  EXPECT_EQ(group.stalls().detected, 1);
  EXPECT_NEAR(ticks_to_stall * 0.1, 8.0, 0.11) << "the monitor's stall time";
  // The re-coverage runs in batches over the next ticks; then the corridor is clear.
  for (int k = 0; k < 10; ++k) (void)group.tick(GroupInput{t += 0.1, states_at(at), {}});
  EXPECT_GE(corridor_gap(), options.target_spacing - 1e-6) << "before the stall: " << before;
  // It arrives: the stall counts as resolved.
  group.report(Arrival{0, id, t, to_flight(sc, site)});
  EXPECT_EQ(group.stalls().resolved, 1);
}

namespace {

// The mission's settings for holding outside the slots: the avoidance's safety distance between claims, and
// 0.7 of the 0.1 m arrival radius outside the ring.
GroupOptions holding_options() {
  GroupOptions options;
  options.slot_spacing = 0.53;
  options.hover_offset = 0.07;
  return options;
}

// The four vehicles held at the corners of a 6 m square (flight coordinates).
std::vector<Vec3> corners() { return {{2, 2, 1}, {8, 2, 1}, {2, 8, 1}, {8, 8, 1}}; }

}  // namespace

TEST(GroupSystem, UavsOnARingHoldOutsideTheirSlotsAndBackOffForANewClaim) {
  const Scenario sc = scenario();
  const GroupOptions options = holding_options();
  GroupSystem group(sc, options);
  const std::vector<Vec3> at = corners();
  (void)group.start(states_at(at));
  const Vec3 site(5, 5, 0);
  const int id = group.add_event(Event{-1, 10.0, site, 2});
  const auto out = group.tick(GroupInput{10.0, states_at(at), {}});
  ASSERT_EQ(out.assignments.size(), 1u);
  const Assignment& a = out.assignments[0];
  std::vector<Vec3> hover(2);
  for (std::size_t k = 0; k < 2; ++k) {
    const auto g = std::find_if(out.goals.begin(), out.goals.end(), [&](const Goal& x) { return x.vehicle == a.vehicles[k]; });
    ASSERT_NE(g, out.goals.end());
    EXPECT_EQ(g->kind, Goal::Kind::event);
    EXPECT_NEAR((g->position - to_flight(sc, a.slots[k])).norm(), 0.0, 1e-12) << "the goal is the slot itself";
    ASSERT_TRUE(g->hover.has_value());
    hover[k] = to_domain(sc, *g->hover);
    // Outwards, 0.07 m, within the arrival radius: |hover - site| = r + 0.07 along the slot's own direction.
    EXPECT_NEAR((hover[k] - a.slots[k]).norm(), 0.07, 1e-9);
    EXPECT_NEAR((hover[k] - site).norm(), sc.vehicle.separation / 2.0 + 0.07, 1e-9);
    EXPECT_LT((hover[k] - a.slots[k]).norm(), sc.vehicle.arrival_radius);
  }
  EXPECT_NEAR((hover[0] - hover[1]).norm(), sc.vehicle.separation + 0.14, 1e-9);
  // A lone event 0.6 m straight out from the first slot: its claim keeps the slots' spacing from that slot,
  // but the UAV holding outside it would be 0.53 m from it, under `keep` (0.6), and the event is no longer on
  // its own (the claim within 2 separations + 0.07 of its ring): both UAVs are sent their slots again, now to
  // hold on them.
  const Vec3 out_dir = (a.slots[0] - site).normalized();
  const Vec3 lone = a.slots[0] + 0.6 * out_dir;
  (void)group.add_event(Event{-1, 11.0, lone, 1});
  const auto next = group.tick(GroupInput{11.0, states_at(at), {}});
  ASSERT_EQ(next.assignments.size(), 1u);
  for (std::size_t k = 0; k < 2; ++k) {
    int resent = 0;
    for (const Goal& g : next.goals) {
      if (g.vehicle != a.vehicles[k]) continue;
      ++resent;
      EXPECT_EQ(g.kind, Goal::Kind::event);
      EXPECT_EQ(g.event, id);
      EXPECT_NEAR((g.position - to_flight(sc, a.slots[k])).norm(), 0.0, 1e-12);
      EXPECT_FALSE(g.hover.has_value()) << "holds on its slot now";
    }
    EXPECT_EQ(resent, 1) << "vehicle " << a.vehicles[k];
  }
}

TEST(GroupSystem, AUavHoldsOutsideOnlyWhereTheRuleLetsIt) {
  // The same rule as hover_point_test.cpp, seen through the Group System: a ring by the domain's side holds
  // outside only where a separation more than the wall clearance is left; an event with another claim near
  // it holds on its slots from the start.
  const Scenario sc = scenario();
  const GroupOptions options = holding_options();
  GroupSystem group(sc, options);
  const std::vector<Vec3> at = corners();
  (void)group.start(states_at(at));
  (void)group.add_event(Event{-1, 10.0, Vec3(5, 0.3, 0), 2});  // its ring crosses y = 0.3, 0.05..0.55 off the side
  const auto out = group.tick(GroupInput{10.0, states_at(at), {}});
  ASSERT_EQ(out.assignments.size(), 1u);
  int by_side = 0;
  for (const Goal& g : out.goals) {
    if (g.kind != Goal::Kind::event) continue;
    ++by_side;
    const Vec3 slot = to_domain(sc, g.position);
    if (g.hover) {
      EXPECT_GE(to_domain(sc, *g.hover).y(), 0.5) << "held outside within a separation of the side";
    } else {
      EXPECT_LT(slot.y() + 0.07, 0.5) << "room to hold outside, and it does not";
    }
  }
  EXPECT_EQ(by_side, 2);
  GroupSystem crowded(sc, options);
  (void)crowded.start(states_at(at));
  (void)crowded.add_event(Event{-1, 11.0, Vec3(5, 5, 0), 1});
  (void)crowded.add_event(Event{-1, 11.0, Vec3(5.9, 5, 0), 2});
  const auto next = crowded.tick(GroupInput{11.0, states_at(at), {}});
  ASSERT_EQ(next.assignments.size(), 2u);
  int event_goals = 0;
  for (const Goal& g : next.goals) {
    if (g.kind != Goal::Kind::event || g.event != 1) continue;
    ++event_goals;
    EXPECT_FALSE(g.hover.has_value()) << "a lone event's claim 0.9 m away: the pair holds on its slots";
  }
  EXPECT_EQ(event_goals, 2);
}
