// plan_flight_path with a FreeSpace: every flown segment keeps the wall clearance from the blocked cells and
// the domain's sides, judged by dense samples against brute force (tests/core/brute_walls.hpp), on random
// obstacle maps; a start whose direct leg would pass a blocked cell's corner goes around it; from and goal in
// one cell keep both ends; and where the plain path (no FreeSpace) keeps the clearance with room to spare,
// the path is that one, unchanged.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "../core/brute_walls.hpp"
#include "../core/debug_share.hpp"
#include "core/free_space.hpp"
#include "core/frame.hpp"
#include "core/grid.hpp"
#include "core/rng.hpp"
#include "individual/planning/flight_path.hpp"
#include "individual/planning/grid_planner.hpp"

namespace ef::planning {
namespace {

using ef::testing::kShare;

using testing_walls::BruteWalls;

constexpr double kClearance = 0.05;  // the avoidance's wall clearance (AvoidanceConfig::wall_clearance)
constexpr double kAltitude = 1.0;

struct Map {
  Grid grid;
  std::vector<Box> boxes;
};

// A random 2-D map: 10 to 21 cells a side of 0.4 to 0.8 m, 5 to 25 % of the cells blocked, and up to
// two boxes (not aligned to the cells) rasterised as a scenario does (scenario.md, "Discretisation").
Map random_map(Rng& rng) {
  const int nx = 10 + static_cast<int>(rng.below(12)), ny = 10 + static_cast<int>(rng.below(12));
  const double cell = rng.uniform(0.4, 0.8);
  Map m{Grid(2, {0, 0, 0}, {nx * cell, ny * cell, 0}, {nx, ny, 1}), {}};
  const double share = rng.uniform(0.05, 0.25);
  for (std::size_t c = 0; c < m.grid.size(); ++c) m.grid.set_blocked(c, rng.uniform() < share);
  const int boxes = static_cast<int>(rng.below(3));
  for (int b = 0; b < boxes; ++b) {
    const Vec3 lo(rng.uniform(0, nx * cell), rng.uniform(0, ny * cell), 0);
    m.boxes.push_back(Box{lo, lo + Vec3(rng.uniform(0.3, 2.0), rng.uniform(0.3, 2.0), 0)});
  }
  for (const Box& b : m.boxes) m.grid.block_box(b);
  return m;
}

// A random point (flight coordinates) that keeps the clearance, by brute force.
Vec3 random_clear_point(const Map& m, const BruteWalls& brute, Rng& rng) {
  for (;;) {
    const Vec3 p(rng.uniform(m.grid.lo()[0], m.grid.hi()[0]), rng.uniform(m.grid.lo()[1], m.grid.hi()[1]), kAltitude);
    if (brute.clear(p, kClearance)) return p;
  }
}

// The smallest brute-force distance to the walls along the path, sampled every `step` (-1: a sample in a
// solid or outside).
double path_distance(const BruteWalls& brute, const std::vector<Vec3>& path, double step) {
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t k = 1; k < path.size(); ++k) nearest = std::min(nearest, brute.segment_distance(path[k - 1], path[k], step));
  return nearest;
}

// The clearance is judged against the blocked cells and the domain's sides (the grid the path is planned on:
// an obstacle box counts by the cells it blocks). The parts of a box outside those cells are not in the grid,
// and a grid step between free cells may pass them nearer than the clearance or cross them: such paths are
// counted and printed, not failed (a limitation of planning on the grid; see the report of this test's commit).
TEST(FlightPathClearance, EverySegmentKeepsTheClearanceOnRandomMaps) {
  int planned = 0, unreachable = 0, replanned = 0, unchanged = 0, old_broken = 0, near_boxes = 0, with_boxes = 0;
  for (std::uint64_t seed = 1; seed <= 80 / kShare; ++seed) {
    Rng rng(seed);
    const Map m = random_map(rng);
    const BruteWalls brute(m.grid, m.boxes), cells(m.grid, {});
    const FreeSpace space(m.grid, m.boxes, kClearance);
    const FlightFrame frame{2, kAltitude};
    GridPlanner planner(m.grid);
    const double smallest_cell = std::min(m.grid.cell_size(0), m.grid.cell_size(1));
    // segment_clear's own step: a path that keeps clearance + step is clear by its test too.
    const double own_step = std::min(kClearance, 0.1 * smallest_cell);
    for (int q = 0; q < 25; ++q) {
      const Vec3 from = random_clear_point(m, brute, rng), goal = random_clear_point(m, brute, rng);
      const auto path = plan_flight_path(m.grid, frame, planner, from, goal, &space);
      const auto plain = plan_flight_path(m.grid, frame, planner, from, goal);
      ASSERT_EQ(path.empty(), plain.empty()) << "seed " << seed << " query " << q;
      if (path.empty()) {
        ++unreachable;
        continue;
      }
      ++planned;
      const std::string where = "seed " + std::to_string(seed) + " query " + std::to_string(q);
      ASSERT_GE(path.size(), 2u) << where;
      EXPECT_EQ(path.front(), from) << where;
      EXPECT_EQ(path.back(), goal) << where;
      const double nearest = path_distance(cells, path, 0.2 * own_step);
      EXPECT_GE(nearest, kClearance - 1e-9) << where << ": from " << from.transpose() << " to " << goal.transpose()
                                            << ", " << path.size() << " points";
      with_boxes += !m.boxes.empty();
      near_boxes += path_distance(brute, path, 0.2 * own_step) < kClearance - 1e-9;
      // Where the plain path keeps the clearance with room to spare (boxes included), it is the path.
      const double plain_nearest = path_distance(brute, plain, 0.2 * own_step);
      old_broken += plain_nearest < kClearance - 1e-9;
      if (plain_nearest >= kClearance + 1.1 * own_step) {
        EXPECT_EQ(path, plain) << where;
        ++unchanged;
      }
      replanned += path != plain;
    }
  }
  EXPECT_GT(planned, 1500 / kShare);
  EXPECT_GT(replanned, 100 / kShare);
  EXPECT_GT(old_broken, 100 / kShare);
  EXPECT_GT(unchanged, 800 / kShare);
  std::printf("[ random maps ] %d paths keep the clearance from the blocked cells and the sides (%d unreachable); "
              "%d differ from the plain path, which broke the clearance %d times; %d plain paths with room to spare "
              "kept as they were. Of the %d paths on maps with boxes, %d pass a box nearer than the clearance\n",
              planned, unreachable, replanned, old_broken, unchanged, with_boxes, near_boxes);
}

// In an open domain every path between points that keep the clearance with room to spare (segment_clear's
// own step) is the straight one, with or without the FreeSpace.
TEST(FlightPathClearance, OpenDomainsKeepTheStraightPath) {
  int compared = 0;
  for (std::uint64_t seed = 500; seed < 520; ++seed) {
    Rng rng(seed);
    const int n = 5 + static_cast<int>(rng.below(20));
    const Map m{Grid(2, {0, 0, 0}, {n * 0.5, n * 0.4, 0}, {n, n, 1}), {}};
    const BruteWalls brute(m.grid, m.boxes);
    const FreeSpace space(m.grid, m.boxes, kClearance);
    GridPlanner planner(m.grid);
    const double room = kClearance + std::min(kClearance, 0.1 * std::min(m.grid.cell_size(0), m.grid.cell_size(1)));
    for (int q = 0; q < 20; ++q) {
      Vec3 from, goal;
      do {
        from = random_clear_point(m, brute, rng);
        goal = random_clear_point(m, brute, rng);
      } while (brute.distance(from) < room || brute.distance(goal) < room);
      const auto path = plan_flight_path(m.grid, FlightFrame{2, kAltitude}, planner, from, goal, &space);
      EXPECT_EQ(path, plan_flight_path(m.grid, FlightFrame{2, kAltitude}, planner, from, goal)) << "seed " << seed;
      EXPECT_EQ(path, (std::vector<Vec3>{from, goal})) << "seed " << seed;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 400);
}

// One blocked cell [4, 5] x [4, 5] of a 1 m grid; the start lies diagonally off its lower left corner (4, 4)
// and the goal on the far side. The cells see each other (line of sight between their centres), so the plain
// path is the straight one from the start itself: it passes the cell's lower right corner at 0.014 m, or
// crosses the cell. With the FreeSpace the path goes round, through the start cell's neighbour below.
TEST(FlightPathClearance, AStartDiagonallyOffABlockedCornerGoesRound) {
  Grid grid(2, {0, 0, 0}, {10, 10, 0}, {10, 10, 1});
  grid.set_blocked(grid.index(4, 4), true);
  const BruteWalls brute(grid, {});
  const FreeSpace space(grid, {}, kClearance);
  GridPlanner planner(grid);
  const FlightFrame frame{2, kAltitude};
  struct Case {
    Vec3 from, goal;
  };
  for (const Case& k : {Case{Vec3(3.94, 3.89, kAltitude), Vec3(8.48, 4.30, kAltitude)},    // grazes (5, 4)
                        Case{Vec3(3.95, 3.92, kAltitude), Vec3(7.94, 4.90, kAltitude)}}) {  // crosses the cell
    ASSERT_TRUE(brute.clear(k.from, kClearance));
    ASSERT_TRUE(brute.clear(k.goal, kClearance));
    const auto plain = plan_flight_path(grid, frame, planner, k.from, k.goal);
    const auto path = plan_flight_path(grid, frame, planner, k.from, k.goal, &space);
    ASSERT_EQ(plain, (std::vector<Vec3>{k.from, k.goal}));
    const double plain_nearest = path_distance(brute, plain, 1e-4);
    EXPECT_LT(plain_nearest, kClearance) << "the case does not cut the corner";
    ASSERT_GE(path.size(), 3u);
    EXPECT_EQ(path.front(), k.from);
    EXPECT_EQ(path.back(), k.goal);
    const double nearest = path_distance(brute, path, 1e-4);
    EXPECT_GE(nearest, kClearance - 1e-9);
    for (std::size_t i = 1; i + 1 < path.size(); ++i)
      EXPECT_LT(path[i].y(), 4.0) << "the path goes round below the cell: point " << i << " " << path[i].transpose();
    std::printf("[ corner ] the plain path keeps %.4f m (-1: through the cell), the clear one %.4f m in %zu points\n",
                plain_nearest, nearest, path.size());
  }
}

// From and goal in one cell, the goal nearer a side than segment_clear's margin (clearance + half its step):
// the direct leg fails its test, and the grid path is that one cell. The path still starts at `from` and
// ends at the goal, every leg clear.
TEST(FlightPathClearance, FromAndGoalInOneCellKeepBothEnds) {
  const Grid grid(2, {0, 0, 0}, {10, 10, 0}, {10, 10, 1});
  const BruteWalls brute(grid, {});
  const FreeSpace space(grid, {}, kClearance);
  GridPlanner planner(grid);
  const FlightFrame frame{2, kAltitude};
  for (const double x : {0.06, 0.07}) {
    const Vec3 from(0.6, 5.3, kAltitude), goal(x, 5.6, kAltitude);
    ASSERT_TRUE(brute.clear(goal, kClearance));
    ASSERT_FALSE(space.segment_clear(from, goal));
    const auto path = plan_flight_path(grid, frame, planner, from, goal, &space);
    ASSERT_GE(path.size(), 2u) << "goal x " << x;
    EXPECT_EQ(path.front(), from) << "goal x " << x;
    EXPECT_EQ(path.back(), goal) << "goal x " << x;
    EXPECT_GE(path_distance(brute, path, 1e-4), kClearance - 1e-9) << "goal x " << x;
  }
}

}  // namespace
}  // namespace ef::planning
