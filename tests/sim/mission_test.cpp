// The mission as a whole, in process: its invariants (generated = served + unserved, failures hand work
// on, external events validated). The end-to-end runs of `eventfleet run` are in tests/cli/run_cli_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <string>

#include <fmt/format.h>

#include "core/error.hpp"
#include "scenario/load_scenario.hpp"
#include "group/coverage/coverage_problem.hpp"
#include "individual/avoidance/safety_filter.hpp"
#include "sim/mission.hpp"
#include "group/coverage/coarsen.hpp"

using namespace ef;

namespace {

Scenario small_scenario(const std::string& extra) {
  const std::string text = R"(version: 1
name: small
domain: {bounds: [[0, 4], [0, 4]], cells: [40, 40]}
demand:
  - {uavs: 1, rate: 0.01, density: uniform}
  - {uavs: 2, rate: 0.01, density: uniform}
fleet:
  vehicles:
    - {id: a, start: [0.5, 0.5]}
    - {id: b, start: [3.5, 0.5]}
    - {id: c, start: [2.0, 3.5]}
)" + extra;
  return parse_scenario(text, "small.yaml", ".");
}

void expect_invariants(const sim::MissionMetrics& m) {
  EXPECT_EQ(m.generated, m.served + m.unserved);
  EXPECT_EQ(m.queued, 0);
  EXPECT_TRUE(std::isfinite(m.mean_waiting_time));
  EXPECT_LE(m.mean_waiting_time, m.p95_waiting_time + 1e-12);
}

}  // namespace

TEST(Mission, ScriptedEventsAreServedWithWaitingTimes) {
  const auto sc = small_scenario(R"(events:
  scripted:
    - {time: 6.0, position: [1.0, 3.0], uavs: 2}
    - {time: 7.0, position: [3.0, 1.0], uavs: 1}
duration: 25
)");
  sim::Mission mission(sc, {});
  // The fleet's positions when each event appears (the events fall on whole seconds).
  std::map<double, std::vector<Vec3>> positions_at;
  while (!mission.finished()) {
    mission.advance(1.0);
    for (const auto& e : sc.scripted_events)
      if (std::abs(mission.time() - e.time) < 1e-9)
        for (const auto& v : mission.vehicles()) positions_at[e.time].push_back(v.position);
  }
  const auto m = mission.metrics();
  expect_invariants(m);
  EXPECT_EQ(m.generated, 2);
  EXPECT_EQ(m.served, 2);
  const double pi = 3.14159265358979323846;
  for (const auto& e : mission.events()) {
    ASSERT_TRUE(e.waiting_time.has_value());
    EXPECT_EQ(static_cast<int>(e.vehicles.size()), e.uavs);
    // No UAV flies faster than max_speed, and the event is served when its m-th UAV is within the arrival
    // radius of its slot, the slots lying on a circle of radius separation / (2 sin(pi / m)) around the
    // event: the wait is at least the m-th smallest distance from the fleet to the event, less that
    // radius and the arrival radius, over max_speed.
    ASSERT_EQ(positions_at.count(e.time), 1u) << "event at " << e.time;
    std::vector<double> distance;
    for (const Vec3& p : positions_at[e.time]) distance.push_back((p.head<2>() - e.position.head<2>()).norm());
    std::sort(distance.begin(), distance.end());
    ASSERT_GE(static_cast<int>(distance.size()), e.uavs);
    const double ring = e.uavs == 1 ? 0.0 : sc.vehicle.separation / (2 * std::sin(pi / e.uavs));
    const double bound = (distance[static_cast<std::size_t>(e.uavs - 1)] - ring - sc.vehicle.arrival_radius) / sc.vehicle.max_speed;
    EXPECT_GT(bound, 0.5) << "the bound must say something here";
    EXPECT_GE(*e.waiting_time, bound) << "event at " << e.time << " for " << e.uavs;
  }
  EXPECT_GT(m.min_separation, 0.9 * sc.vehicle.separation);
  EXPECT_GT(mission.coverage_bound(), 0.0);
}

TEST(Mission, ExternalEventsAreValidatedAndFailuresHandOn) {
  const auto sc = small_scenario("duration: 30\n");
  sim::Mission mission(sc, {});
  mission.advance(2.0);
  EXPECT_THROW(mission.submit_event(Vec3(5, 1, 0), 1), InputError);  // outside
  EXPECT_THROW(mission.submit_event(Vec3(1, 1, 0), 4), InputError);  // above the fleet
  EXPECT_THROW(mission.submit_event(Vec3(1, 1, 0), 0), InputError);
  EXPECT_EQ(mission.metrics().generated, 0);  // nothing changed
  const int id = mission.submit_event(Vec3(2.0, 2.0, 0), 2);
  mission.advance(0.3);
  // Fail one of its UAVs before they arrive: the event takes another and is still served.
  int victim = -1;
  const auto vs = mission.vehicles();
  for (std::size_t i = 0; i < vs.size(); ++i)
    if (vs[i].event == id) victim = static_cast<int>(i);
  ASSERT_GE(victim, 0);
  mission.set_failed(victim, true);
  while (!mission.finished()) mission.advance(1.0);
  const auto events = mission.events();
  ASSERT_EQ(events.size(), 1u);
  EXPECT_TRUE(events[0].served);
  EXPECT_EQ(events[0].source, "external");
  EXPECT_EQ(mission.vehicles()[static_cast<std::size_t>(victim)].status, sim::VehicleStatus::failed);
  expect_invariants(mission.metrics());
}

TEST(Mission, RegionsCoverEveryFreeCell) {
  const auto sc = small_scenario("duration: 2\n");
  sim::Mission mission(sc, {});
  const auto r = mission.regions();
  ASSERT_EQ(r.levels, 2);
  for (std::size_t c = 0; c < sc.grid.size(); ++c) {
    EXPECT_GE(r.owner[0][c], 0);
    EXPECT_NE(r.owner[0][c], r.owner[1][c]);  // the m-th closest are distinct UAVs
  }
}

TEST(Recoverage, CoarseDemandIsTheBlockSumOfTheFine) {
  const std::string text = R"(version: 1
domain:
  bounds: [[0, 12], [0, 6]]
  cells: [130, 60]
  obstacles: [{min: [3.0, 1.0], max: [5.0, 2.0]}]
demand:
  - {uavs: 1, rate: 0.3, density: uniform}
  - uavs: 2
    rate: 0.1
    density: {gaussians: [{mean: [8, 3], sigma: [1.5, 1.0], weight: 1.0}]}
fleet: {count: 3}
)";
  const auto sc = parse_scenario(text, "coarse.yaml", ".");
  const auto fine = coverage::make_coverage_problem(sc);
  const auto coarse = coverage::coarsen(fine, 64);
  // 130 cells: the smallest factor >= ceil(130 / 64) = 3 that divides 130 is 5; 60 cells: 60 / 64 -> 1.
  ASSERT_EQ(coarse.grid.cells()[0], 26);
  ASSERT_EQ(coarse.grid.cells()[1], 60);
  EXPECT_EQ(coarse.grid.lo(), fine.grid.lo());
  EXPECT_EQ(coarse.grid.hi(), fine.grid.hi());
  ASSERT_EQ(coarse.levels(), fine.levels());
  for (int m = 0; m < fine.levels(); ++m) {
    const auto& f = fine.density[static_cast<std::size_t>(m)];
    const auto& c = coarse.density[static_cast<std::size_t>(m)];
    double fine_total = 0.0, coarse_total = 0.0;
    for (double v : f) fine_total += v;
    for (double v : c) coarse_total += v;
    EXPECT_NEAR(coarse_total, fine_total, 1e-12 * fine_total);  // every level keeps its rate
    // Independently: drop every fine cell centre into the coarse cell that contains it geometrically.
    std::vector<double> sum(coarse.grid.size(), 0.0);
    std::vector<int> free_cells(coarse.grid.size(), 0);
    for (std::size_t j = 0; j < fine.grid.size(); ++j) {
      const auto pc = coarse.grid.cell_of(fine.grid.centre(j));
      ASSERT_TRUE(pc.has_value());
      const std::size_t cc = coarse.grid.index((*pc)[0], (*pc)[1], (*pc)[2]);
      sum[cc] += f[j];
      free_cells[cc] += fine.grid.blocked(j) ? 0 : 1;
    }
    for (std::size_t cc = 0; cc < coarse.grid.size(); ++cc) {
      EXPECT_NEAR(c[cc], sum[cc], 1e-15 + 1e-12 * sum[cc]);
      EXPECT_EQ(coarse.grid.blocked(cc), free_cells[cc] == 0);
    }
  }
  // A grid already small enough comes back unchanged.
  const auto same = coverage::coarsen(coarse, 64);
  EXPECT_EQ(same.grid.cells(), coarse.grid.cells());
  EXPECT_EQ(same.density, coarse.density);
}

TEST(Mission, FreeTargetsKeepThePassingRange) {
  // Two UAVs and only two-UAV demand: the optimum puts both at the centre (ERRATA note 8). Their
  // targets are separated, and by the safety filter's passing range, so that they never crawl side by
  // side at the filter's passing speed.
  const std::string text = R"(version: 1
domain: {bounds: [[0, 6], [0, 6]], cells: [60, 60]}
demand:
  - {uavs: 2, rate: 0.01, density: uniform}
fleet:
  vehicles:
    - {id: a, start: [0.5, 0.5]}
    - {id: b, start: [5.5, 5.5]}
duration: 15
)";
  const auto sc = parse_scenario(text, "pair.yaml", ".");
  const double spacing = std::max(sc.vehicle.separation, avoidance::avoidance_config(sc.vehicle).pass_range);
  ASSERT_GT(spacing, sc.vehicle.separation);
  sim::Mission mission(sc, {});
  while (!mission.finished()) mission.advance(1.0);
  const auto vs = mission.vehicles();
  ASSERT_EQ(vs.size(), 2u);
  const double gap = (vs[0].goal - vs[1].goal).norm();
  EXPECT_GE(gap, spacing - 1e-6);
  EXPECT_LE(gap, spacing + 0.1);  // no further apart than the separation needs: both near the centre
  for (const auto& v : vs) {
    EXPECT_LT((v.goal.head<2>() - Vec3(3, 3, 0).head<2>()).norm(), spacing);
    EXPECT_LT((v.position - v.goal).norm(), sc.vehicle.arrival_radius);  // and they got there
  }
}

TEST(Mission, ArrivingPairsKeepTheSeparation) {
  // multi-uav with seed 5: at t = 955 s the two UAVs of a 2-UAV event arrive one behind the other at
  // slots one separation apart, the leader braking to its stop. The barrier's credit for a neighbour
  // moving away once outlasted the leader's motion and the pair came to 0.483 m; the credit now shrinks
  // with how much the neighbour means to slow down.
  Scenario sc = load_scenario(std::string(EVENTFLEET_SOURCE_DIR) + "/scenarios/multi-uav.yaml");
  sc.seed = 5;
  sc.duration = 960.0;
  const double window_start = 945.0;
  sim::Mission mission(sc, {});
  while (mission.time() < window_start - 10.0 + 1e-9) mission.advance(10.0);
  // Through the window in small steps: per 2-UAV event, when each of its UAVs first came within the
  // arrival radius of its slot, and how close the two came to each other meanwhile.
  struct Pair {
    std::map<std::string, double> arrival;
    double closest = std::numeric_limits<double>::infinity();
  };
  std::map<int, Pair> pairs;
  std::map<int, int> uavs_of;
  for (const auto& e : mission.events()) uavs_of[e.id] = e.uavs;
  while (!mission.finished()) {
    mission.advance(0.01);
    for (const auto& e : mission.events()) uavs_of[e.id] = e.uavs;
    const auto vs = mission.vehicles();
    for (std::size_t i = 0; i < vs.size(); ++i) {
      if (vs[i].event < 0 || uavs_of[vs[i].event] != 2) continue;
      Pair& pair = pairs[vs[i].event];
      if ((vs[i].position - vs[i].goal).norm() < sc.vehicle.arrival_radius) pair.arrival.emplace(vs[i].id, mission.time());
      for (std::size_t j = i + 1; j < vs.size(); ++j)
        if (vs[j].event == vs[i].event) pair.closest = std::min(pair.closest, (vs[i].position - vs[j].position).norm());
    }
  }
  // The situation the test is named for: a pair of one event arriving within three seconds of each other
  // in the window, close (within two separations) on the way in.
  std::string seen;
  const Pair* arriving = nullptr;
  for (const auto& [id, pair] : pairs) {
    seen += fmt::format("event {}: closest {:.4f} m, arrivals", id, pair.closest);
    for (const auto& [v, t] : pair.arrival) seen += fmt::format(" {} at {:.2f} s", v, t);
    seen += "\n";
    if (pair.arrival.size() != 2) continue;
    const double first = pair.arrival.begin()->second, second = std::next(pair.arrival.begin())->second;
    if (std::min(first, second) >= window_start && std::abs(first - second) <= 3.0 &&
        pair.closest < 2 * sc.vehicle.separation)
      arriving = &pair;
  }
  ASSERT_NE(arriving, nullptr) << "no 2-UAV event's pair arrives together after " << window_start << " s:\n" << seen;
  EXPECT_GE(arriving->closest, sc.vehicle.separation) << seen;
  EXPECT_EQ(mission.metrics().separation_violations, 0);
  EXPECT_GE(mission.metrics().min_separation, sc.vehicle.separation);
  expect_invariants(mission.metrics());
}
