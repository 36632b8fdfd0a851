// FreeSpace (the domain's walls) against brute force (brute_walls.hpp: every blocked cell a solid closed
// square, every obstacle box a solid, the domain's sides walls, each query visiting all of them), on random
// grids with random cell sizes, blocked cells and obstacle boxes that are not aligned to the cells.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "brute_walls.hpp"
#include "debug_share.hpp"
#include "core/free_space.hpp"
#include "core/grid.hpp"
#include "core/rng.hpp"

namespace ef {
namespace {

using ef::testing::kShare;

using testing_walls::BruteWalls;

struct World {
  Grid grid;
  std::vector<Box> boxes;
  double clearance = 0.0;  // as asked (FreeSpace caps it)
};

double smallest_cell(const Grid& g) {
  double s = std::numeric_limits<double>::infinity();
  for (int d = 0; d < g.dims(); ++d) s = std::min(s, g.cell_size(d));
  return s;
}

// A random world in `dims` dimensions: random origin, cell counts and (per axis) cell sizes, about a fifth
// of the cells blocked, up to three boxes anywhere (some reaching out of the domain), and a clearance that
// is sometimes above FreeSpace's cap.
World random_world(int dims, Rng& rng) {
  std::array<double, 3> lo{0, 0, 0}, hi{0, 0, 0};
  std::array<int, 3> cells{1, 1, 1};
  for (int d = 0; d < dims; ++d) {
    const auto k = static_cast<std::size_t>(d);
    cells[k] = 3 + static_cast<int>(rng.below(dims == 3 ? 5 : 10));
    lo[k] = rng.uniform(-3, 3);
    hi[k] = lo[k] + cells[k] * rng.uniform(0.3, 1.4);
  }
  World w{Grid(dims, lo, hi, cells), {}, 0.0};
  const double blocked_share = rng.uniform(0.05, 0.3);
  for (std::size_t c = 0; c < w.grid.size(); ++c) w.grid.set_blocked(c, rng.uniform() < blocked_share);
  const int boxes = static_cast<int>(rng.below(4));
  for (int b = 0; b < boxes; ++b) {
    Box box;
    for (int d = 0; d < dims; ++d) {
      const auto k = static_cast<std::size_t>(d);
      const double extent = hi[k] - lo[k];
      const double a = rng.uniform(lo[k] - 0.1 * extent, hi[k]), width = rng.uniform(0.1, 0.4) * extent;
      box.min[d] = a;
      box.max[d] = a + width;
    }
    w.boxes.push_back(box);
  }
  // As a scenario rasterises its boxes (scenario.md, "Discretisation") in half the worlds.
  if (rng.uniform() < 0.5)
    for (const Box& box : w.boxes) w.grid.block_box(box);
  w.clearance = rng.uniform() < 0.1 ? 0.0 : rng.uniform(0.0, 0.6) * smallest_cell(w.grid);
  return w;
}

Vec3 random_point(const Grid& g, Rng& rng, double beyond) {
  Vec3 p(rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-5, 5));  // unused coordinates: anything
  for (int d = 0; d < g.dims(); ++d)
    p[d] = rng.uniform(g.lo()[static_cast<std::size_t>(d)] - beyond, g.hi()[static_cast<std::size_t>(d)] + beyond);
  return p;
}

// The distance from q to the nearest wall surface (a solid's boundary or inside it, or a domain side).
double foot_gap(const BruteWalls& brute, const Grid& g, const Vec3& q) {
  double best = std::numeric_limits<double>::infinity();
  for (const Box& b : brute.solids()) best = std::min(best, brute.box_distance(b, q));
  for (int d = 0; d < g.dims(); ++d)
    best = std::min({best, std::abs(q[d] - g.lo()[static_cast<std::size_t>(d)]),
                     std::abs(g.hi()[static_cast<std::size_t>(d)] - q[d])});
  return best;
}

// One random world of `dims` dimensions against brute force. Returns counts of the cases visited.
struct Visited {
  int distances = 0, inside = 0, clamped = 0, walls = 0, segments_clear = 0, segments_blocked = 0;
  int without_clear_centre = 0;  // worlds
};

void check_world(int dims, std::uint64_t seed, Visited& v) {
  Rng rng(seed);
  const World w = random_world(dims, rng);
  const FreeSpace space(w.grid, w.boxes, w.clearance);
  const BruteWalls brute(w.grid, w.boxes);
  const double c = std::min(w.clearance, 0.4 * smallest_cell(w.grid));
  ASSERT_EQ(space.clearance(), c) << "seed " << seed;
  ASSERT_EQ(space.dims(), dims);
  ASSERT_TRUE(space.bounded());

  // Every free cell centre keeps the clearance from the sides and the blocked cells (the reason for the cap).
  const BruteWalls cells_only(w.grid, {});
  for (std::size_t k = 0; k < w.grid.size(); ++k)
    if (!w.grid.blocked(k)) {
      ASSERT_GE(cells_only.distance(w.grid.centre(k)), c) << "seed " << seed << " cell " << k;
    }

  // clamp() falls back to the nearest clear free cell centre, so it promises a clear point where one of
  // them is clear (a world whose boxes cover every free cell to within the clearance may have none).
  bool some_centre_clear = false;
  for (std::size_t k = 0; k < w.grid.size(); ++k)
    some_centre_clear = some_centre_clear || (!w.grid.blocked(k) && brute.clear(w.grid.centre(k), c));
  v.without_clear_centre += some_centre_clear ? 0 : 1;

  std::vector<FreeSpace::Wall> walls;
  for (int n = 0; n < 300; ++n) {
    const Vec3 p = random_point(w.grid, rng, 0.8);
    const bool solid = brute.in_solid(p);
    const bool inside = brute.in_domain(p);
    ASSERT_EQ(space.in_solid(p), solid) << "seed " << seed << " point " << p.transpose();
    const double reach = rng.uniform(0.05, 3.0);
    if (inside && !solid) {
      const double exact = brute.distance(p);
      ASSERT_NEAR(space.wall_distance(p, reach), std::min(exact, reach), 1e-9)
          << "seed " << seed << " point " << p.transpose() << " reach " << reach;
      ++v.distances;
      // walls_near: nearest first, none nearer than the nearest wall nor beyond the reach, each one's foot
      // p - distance * normal on a wall, and the nearest one's normal pointing away from it.
      const std::size_t most = 1 + rng.below(10);
      space.walls_near(p, reach, walls, most);
      ASSERT_LE(walls.size(), most);
      if (exact <= reach) {
        ASSERT_FALSE(walls.empty()) << "seed " << seed << " point " << p.transpose();
        EXPECT_NEAR(walls.front().distance, exact, 1e-9) << "seed " << seed;
      }
      for (std::size_t k = 0; k < walls.size(); ++k) {
        const auto& wall = walls[k];
        EXPECT_NEAR(wall.normal.norm(), 1.0, 1e-12) << "seed " << seed;
        EXPECT_GE(wall.distance, exact - 1e-9) << "seed " << seed;
        EXPECT_LE(wall.distance, reach + 1e-12) << "seed " << seed;
        if (k > 0) {
          EXPECT_LE(walls[k - 1].distance, wall.distance) << "seed " << seed;
        }
        const Vec3 foot = p - wall.distance * wall.normal;
        EXPECT_LT(foot_gap(brute, w.grid, foot), 1e-9)
            << "seed " << seed << " point " << p.transpose() << " wall " << k << " normal "
            << wall.normal.transpose() << " distance " << wall.distance;
        ++v.walls;
      }
      if (!walls.empty() && exact > 1e-6) {
        const double eps = 1e-7;
        EXPECT_GT(brute.distance(p + eps * walls.front().normal), exact + 0.5 * eps)
            << "seed " << seed << " point " << p.transpose() << " normal " << walls.front().normal.transpose();
      }
    } else {
      // In a solid or outside the domain: a negative distance.
      EXPECT_LT(space.wall_distance(p, reach), 0.0) << "seed " << seed << " point " << p.transpose();
      ++v.inside;
    }
    // clear() is the brute force's clear (away from the tolerance band), clamp() lands on a clear point,
    // keeps the unused coordinates, and leaves a clear point where it is.
    const bool want_clear = inside && !solid && brute.distance(p) >= c - 1e-9;
    if (!inside || solid || std::abs(brute.distance(p) - c) > 1e-7) {
      ASSERT_EQ(space.clear(p), want_clear) << "seed " << seed << " point " << p.transpose();
    }
    const Vec3 q = space.clamp(p);
    for (int d = dims; d < 3; ++d) EXPECT_EQ(q[d], p[d]) << "seed " << seed << " coordinate " << d;
    if (!some_centre_clear) continue;
    EXPECT_TRUE(brute.clear(q, c)) << "seed " << seed << " clamp(" << p.transpose() << ") = " << q.transpose()
                                   << " at distance " << brute.distance(q) << " (in solid " << brute.in_solid(q)
                                   << ", in domain " << brute.in_domain(q) << "), clearance " << c;
    EXPECT_TRUE(space.clear(q)) << "seed " << seed;
    if (space.clear(p)) {
      EXPECT_EQ(q, p) << "seed " << seed;
    } else {
      ++v.clamped;
    }
  }

  // segment_clear: true only where dense samples keep the clearance; true wherever they keep it with the
  // margin its own sampling needs (clearance + its step).
  const double own_step = c > 0.0 ? std::min(c, 0.1 * smallest_cell(w.grid)) : 0.1 * smallest_cell(w.grid);
  const double dense = std::max(0.05 * own_step, 1e-3);
  for (int n = 0; n < 60; ++n) {
    const Vec3 a = random_point(w.grid, rng, 0.0);
    Vec3 b = a;
    for (int d = 0; d < dims; ++d) b[d] += rng.uniform(-1.5, 1.5);
    if (!brute.in_domain(b)) continue;
    const double nearest = brute.segment_distance(a, b, dense);
    if (space.segment_clear(a, b)) {
      EXPECT_GE(nearest, c - 1e-9) << "seed " << seed << " segment " << a.transpose() << " -> " << b.transpose();
      ++v.segments_clear;
    } else {
      EXPECT_LT(nearest, c + own_step + dense) << "seed " << seed << " segment " << a.transpose() << " -> "
                                              << b.transpose() << " keeps " << nearest << " but is not clear";
      ++v.segments_blocked;
    }
  }
}

TEST(FreeSpace, TwoDimensionsAgreeWithBruteForce) {
  Visited v;
  for (std::uint64_t seed = 1; seed <= 60 / kShare; ++seed) {
    check_world(2, seed, v);
    if (HasFatalFailure()) return;
  }
  EXPECT_GT(v.distances, 5000 / kShare);
  EXPECT_GT(v.inside, 3000 / kShare);
  EXPECT_GT(v.clamped, 3000 / kShare);
  EXPECT_GT(v.walls, 5000 / kShare);
  EXPECT_GT(v.segments_clear, 300 / kShare);
  EXPECT_GT(v.segments_blocked, 300 / kShare);
  std::printf("[ 2-D ] %d distances, %d points in solids or outside, %d clamped, %d walls, %d clear and %d blocked "
              "segments; %d worlds without a clear cell centre\n",
              v.distances, v.inside, v.clamped, v.walls, v.segments_clear, v.segments_blocked, v.without_clear_centre);
}

TEST(FreeSpace, OneDimensionAgreesWithBruteForce) {
  Visited v;
  for (std::uint64_t seed = 101; seed <= 100 + 60 / kShare; ++seed) {
    check_world(1, seed, v);
    if (HasFatalFailure()) return;
  }
  EXPECT_GT(v.distances, 3000 / kShare);
  EXPECT_GT(v.clamped, 3000 / kShare);
  EXPECT_GT(v.segments_clear, 100 / kShare);
  EXPECT_GT(v.segments_blocked, 100 / kShare);
  std::printf("[ 1-D ] %d distances, %d points in solids or outside, %d clamped, %d clear and %d blocked segments; "
              "%d worlds without a clear cell centre\n",
              v.distances, v.inside, v.clamped, v.segments_clear, v.segments_blocked, v.without_clear_centre);
}

TEST(FreeSpace, ThreeDimensionsAgreeWithBruteForce) {
  Visited v;
  for (std::uint64_t seed = 201; seed <= 200 + 40 / kShare; ++seed) {
    check_world(3, seed, v);
    if (HasFatalFailure()) return;
  }
  EXPECT_GT(v.distances, 2000 / kShare);
  EXPECT_GT(v.clamped, 3000 / kShare);
  EXPECT_GT(v.segments_clear, 100 / kShare);
  EXPECT_GT(v.segments_blocked, 100 / kShare);
  std::printf("[ 3-D ] %d distances, %d points in solids or outside, %d clamped, %d clear and %d blocked segments; "
              "%d worlds without a clear cell centre\n",
              v.distances, v.inside, v.clamped, v.segments_clear, v.segments_blocked, v.without_clear_centre);
}

// Without clearance, a point in a blocked cell next to the corner of a box inside that cell: pushed out of
// the cell's solid through the box's corner, it lands just inside the box (by less than the tolerance along
// one axis, for a push that is nearly along the other). clamp() must not stop there.
TEST(FreeSpace, ClampWithoutClearanceLeavesOverlappingSolids) {
  Grid grid(2, {0, 0, 0}, {4, 4, 0}, {4, 4, 1});
  grid.set_blocked(grid.index(1, 1), true);                                 // the cell [1, 2] x [1, 2]
  const std::vector<Box> boxes{Box{Vec3(1.5, 1.0, 0), Vec3(1.8, 1.4, 0)}};  // in it, corner (1.5, 1.4)
  const FreeSpace space(grid, boxes, 0.0);
  const BruteWalls brute(grid, boxes);
  int checked = 0;
  for (const double degrees : {5.0, 10.0, 15.0, 20.0, 70.0, 75.0, 80.0, 85.0}) {
    const double a = degrees * std::numbers::pi / 180.0;
    const Vec3 p = Vec3(1.5, 1.4, 1.0) + 0.06 * Vec3(-std::cos(a), std::sin(a), 0.0);
    ASSERT_TRUE(brute.in_solid(p));
    const Vec3 q = space.clamp(p);
    EXPECT_FALSE(brute.in_solid(q)) << degrees << " degrees: clamp(" << p.transpose() << ") = " << q.transpose();
    EXPECT_TRUE(space.clear(q)) << degrees << " degrees: clamp(" << p.transpose() << ") = " << q.transpose();
    ++checked;
  }
  EXPECT_EQ(checked, 8);
}

// The nearest clear point to p on a square lattice of step h around p, within `radius` (+inf if none).
double nearest_clear_on_lattice(const BruteWalls& brute, double clearance, const Vec3& p, double radius, double h) {
  double best = std::numeric_limits<double>::infinity();
  const int n = static_cast<int>(std::ceil(radius / h));
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j) {
      const double d = h * std::hypot(i, j);
      if (d > radius || d >= best) continue;
      if (brute.clear(p + Vec3(i * h, j * h, 0.0), clearance)) best = d;
    }
  return best;
}

// Where the walls are few (one box in an open domain, a corner of the domain, a box near that corner),
// clamp() moves p no farther than the nearest clear point of a fine lattice.
TEST(FreeSpace, ClampMovesNoFartherThanTheNearestClearLatticePoint) {
  const Grid grid(2, {0, 0, 0}, {6, 5, 0}, {6, 5, 1});  // 1 m cells, nothing blocked
  struct Case {
    const char* name;
    std::vector<Box> boxes;
    Vec3 lo, hi;  // where p is drawn
  };
  const std::vector<Case> cases{
      {"one box", {Box{Vec3(2.3, 1.7, 0), Vec3(3.05, 2.4, 0)}}, Vec3(2.0, 1.4, 0), Vec3(3.35, 2.7, 0)},
      {"the domain's corner", {}, Vec3(-0.4, -0.4, 0), Vec3(0.5, 0.5, 0)},
      // Gaps of 0.7 and 0.8 m to the sides: wider than twice the clearance.
      {"a box near the corner", {Box{Vec3(4.9, 3.9, 0), Vec3(5.3, 4.2, 0)}}, Vec3(4.5, 3.5, 0), Vec3(6.3, 5.3, 0)},
  };
  const double h = 0.002;
  int compared = 0;
  for (const Case& k : cases) {
    const double clearance = 0.3;
    const FreeSpace space(grid, k.boxes, clearance);
    const BruteWalls brute(grid, k.boxes);
    const std::uint64_t seed = 7000 + static_cast<std::uint64_t>(&k - cases.data());
    Rng rng(seed);
    for (int n = 0; n < 25; ++n) {
      const Vec3 p(rng.uniform(k.lo.x(), k.hi.x()), rng.uniform(k.lo.y(), k.hi.y()), 1.0);
      const Vec3 q = space.clamp(p);
      const double moved = (q - p).norm();
      ASSERT_TRUE(brute.clear(q, clearance)) << k.name << ", seed " << seed << ": " << q.transpose();
      const double lattice = nearest_clear_on_lattice(brute, clearance, p, moved + 2.0 * h, h);
      EXPECT_LE(moved, lattice + 1e-6) << k.name << ", seed " << seed << ": clamp(" << p.transpose() << ") = "
                                       << q.transpose() << " moved " << moved << ", a clear lattice point at "
                                       << lattice;
      compared += moved > 0.0;
    }
  }
  EXPECT_GT(compared, 50);
}

}  // namespace
}  // namespace ef
