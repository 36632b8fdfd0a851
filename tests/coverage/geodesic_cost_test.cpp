// The coverage cost, gradient, regions and optimiser under the geodesic distance (scenario.md,
// "Geodesic distance"), against: the Euclidean kernel where nothing is in the way, the exact
// visibility-graph distance on random maps (geodesic_reference.hpp), the plain definition with one
// field per UAV (evaluate_coverage_reference), central finite differences, and a wall with a door.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/grid.hpp"
#include "core/rng.hpp"
#include "group/coverage/coarsen.hpp"
#include "group/coverage/coverage_cost.hpp"
#include "group/coverage/coverage_problem.hpp"
#include "group/coverage/geodesic_field.hpp"
#include "group/coverage/optimiser.hpp"
#include "scenario/load_scenario.hpp"
#include "geodesic_reference.hpp"
#include "test_support.hpp"

using namespace ef;
using namespace ef::coverage;
using namespace ef::coverage::geodesic_testing;

namespace {

CoverageProblem with_distance(CoverageProblem p, DistanceKind d) {
  p.distance = d;
  return p;
}

// A random problem on `grid` (1-3 levels, Gaussian mixtures), squared or travel_time.
CoverageProblem random_geodesic_problem(const Grid& grid, Rng& rng, int levels, CostKind cost, int n) {
  return with_distance(ef::coverage::testing::random_problem(grid, rng, levels, cost, n), DistanceKind::geodesic);
}

std::vector<Vec3> free_points(const Grid& grid, Rng& rng, int n) {
  std::vector<Vec3> p;
  for (int i = 0; i < n; ++i) p.push_back(random_free_point(grid, rng));
  return p;
}

std::string trace_of(const char* what, std::uint64_t seed) {
  std::string s = what;
  s += " seed ";
  s += std::to_string(seed);
  return s;
}

// Whether every cell's labels (source and first corner of the path) are the same at a and b.
bool same_paths(const Grid& grid, const std::vector<Vec3>& a, const std::vector<Vec3>& b, int levels) {
  const GeodesicLabels la = geodesic_nearest(grid, a, levels), lb = geodesic_nearest(grid, b, levels);
  for (std::size_t c = 0; c < grid.size(); ++c)
    for (int m = 0; m < levels; ++m) {
      const GeodesicLabel &x = la.at(c)[static_cast<std::size_t>(m)], &y = lb.at(c)[static_cast<std::size_t>(m)];
      if (x.source != y.source || x.first_hop != y.first_hop) return false;
    }
  return true;
}

}  // namespace

// Without obstacles the geodesic distance is the Euclidean one: same cost, gradient, masses and
// regions as the Euclidean kernel (to rounding), and the optimiser reaches the same optimum.
TEST(GeodesicCost, EqualsTheEuclideanKernelWithoutObstacles) {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    SCOPED_TRACE(trace_of("open", seed));
    Rng rng(seed);
    const Grid grid = open_grid(16 + static_cast<int>(rng.below(30)), 16 + static_cast<int>(rng.below(30)), rng.uniform(2, 8), rng.uniform(2, 8));
    const int levels = 1 + static_cast<int>(rng.below(3)), n = levels + static_cast<int>(rng.below(6));
    const CostKind cost = seed % 2 ? CostKind::squared : CostKind::travel_time;
    CoverageProblem euclid = ef::coverage::testing::random_problem(grid, rng, levels, cost, n);
    // Equal speeds: with unequal ones the Euclidean order is by f_i and the geodesic one by distance.
    if (cost == CostKind::travel_time) euclid.speeds.assign(static_cast<std::size_t>(n), 1.7);
    const CoverageProblem geo = with_distance(euclid, DistanceKind::geodesic);
    const auto p = free_points(grid, rng, n);
    const CoverageEvaluation a = evaluate_coverage(euclid, p), b = evaluate_coverage(geo, p);
    EXPECT_NEAR(b.cost, a.cost, 1e-10 * a.cost);
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      EXPECT_LE((b.gradient[k] - a.gradient[k]).norm(), 1e-9 * (1.0 + a.gradient[k].norm())) << "uav " << i;
      EXPECT_NEAR(b.mass[k], a.mass[k], 1e-12 * (1.0 + a.mass[k])) << "uav " << i;
      EXPECT_NEAR(b.step_scale[k], a.step_scale[k], 1e-9 * (1.0 + a.step_scale[k])) << "uav " << i;
    }
    EXPECT_EQ(responsibility_regions(geo, p).owner, responsibility_regions(euclid, p).owner);
    OptimiserOptions opt;
    opt.starts = 1;
    opt.max_iterations = 200;
    const CoverageResult ra = optimise_coverage(euclid, p, opt), rb = optimise_coverage(geo, p, opt);
    EXPECT_NEAR(rb.cost, ra.cost, 1e-6 * ra.cost);
    for (int i = 0; i < n; ++i)
      EXPECT_LE((rb.positions[static_cast<std::size_t>(i)] - ra.positions[static_cast<std::size_t>(i)]).norm(), 1e-3 * grid.cell_size(0)) << "uav " << i;
  }
}

// The cost against the exact geodesic distance, and the regions against the exact order, on random maps.
TEST(GeodesicCost, WithinHalfAPercentOfTheExactCostOnRandomMaps) {
  constexpr double kCellBound = 0.03;  // per-cell distance error of the propagation (geodesic_field_test)
  double worst = 0.0;
  int maps = 0;
  std::size_t cells_compared = 0, regions_differ = 0;
  for (std::uint64_t seed = 2000; seed < 2040; ++seed) {
    SCOPED_TRACE(trace_of("map", seed));
    Rng rng(seed);
    const Grid grid = random_map(rng, seed % 4 != 3);
    if (grid.free_count() < 20) continue;
    const int levels = 1 + static_cast<int>(rng.below(3)), n = levels + static_cast<int>(rng.below(5));
    const CostKind cost = seed % 2 ? CostKind::squared : CostKind::travel_time;
    const CoverageProblem problem = random_geodesic_problem(grid, rng, levels, cost, n);
    const auto p = free_points(grid, rng, n);
    const Reference ref(grid);
    std::vector<std::vector<double>> exact;
    for (const Vec3& q : p) exact.push_back(ref.field(q));
    double exact_cost = 0.0;
    const ResponsibilityRegions z = responsibility_regions(problem, p);
    for (std::size_t c = 0; c < grid.size(); ++c) {
      if (grid.blocked(c)) continue;
      std::vector<std::pair<double, int>> ranked;
      for (int i = 0; i < n; ++i)
        if (exact[static_cast<std::size_t>(i)][c] < kInf) ranked.emplace_back(exact[static_cast<std::size_t>(i)][c], i);
      std::sort(ranked.begin(), ranked.end());
      for (int m = 0; m < levels; ++m) {
        const int owner = z.owner[static_cast<std::size_t>(m)][c];
        if (static_cast<std::size_t>(m) >= ranked.size()) {
          EXPECT_EQ(owner, -1) << "cell " << c << " level " << m + 1 << ": no UAV reaches it";
          continue;
        }
        const auto [d, i] = ranked[static_cast<std::size_t>(m)];
        exact_cost += problem.density[static_cast<std::size_t>(m)][c] * problem.f(static_cast<std::size_t>(i), d);
        ++cells_compared;
        if (owner == i) continue;
        ++regions_differ;
        // A different owner only where the two distances tie within the propagation's bound.
        ASSERT_GE(owner, 0) << "cell " << c;
        EXPECT_LE(std::abs(exact[static_cast<std::size_t>(owner)][c] - d), kCellBound * d + 1e-12)
            << "cell " << c << " level " << m + 1 << ": owner " << owner << " instead of " << i;
      }
    }
    const double got = evaluate_coverage(problem, p).cost;
    ASSERT_GT(exact_cost, 0.0);
    const double rel = std::abs(got - exact_cost) / exact_cost;
    worst = std::max(worst, rel);
    EXPECT_LE(rel, 0.005) << "cost " << got << " against exact " << exact_cost;
    ++maps;
  }
  EXPECT_GT(maps, 30);
  std::printf("geodesic coverage cost vs exact: %d maps, max relative error %.3g; %zu of %zu (cell, level) owners "
              "differ, all within the tie bound\n",
              maps, worst, regions_differ, cells_compared);
}

// The kernel's one multi-source propagation against the plain definition (one field per UAV, every
// UAV ranked at every cell).
TEST(GeodesicCost, MatchesThePlainDefinitionWithOneFieldPerUav) {
  for (std::uint64_t seed = 3000; seed < 3020; ++seed) {
    SCOPED_TRACE(trace_of("map", seed));
    Rng rng(seed);
    const Grid grid = random_map(rng, true);
    if (grid.free_count() < 20) continue;
    const int levels = 1 + static_cast<int>(rng.below(3)), n = levels + static_cast<int>(rng.below(6));
    const CoverageProblem problem = random_geodesic_problem(grid, rng, levels, seed % 2 ? CostKind::squared : CostKind::travel_time, n);
    const auto p = free_points(grid, rng, n);
    const CoverageEvaluation a = evaluate_coverage(problem, p), ref = evaluate_coverage_reference(problem, p);
    EXPECT_NEAR(a.cost, ref.cost, 1e-3 * ref.cost);
    double mass = 0.0;
    for (double v : ref.mass) mass += v;
    for (int i = 0; i < n; ++i) EXPECT_NEAR(a.mass[static_cast<std::size_t>(i)], ref.mass[static_cast<std::size_t>(i)], 0.02 * mass) << "uav " << i;
  }
}

// dJ/dp by central differences of J, at positions where no cell's owner or path switches within the
// step (the propagation's labels, source and first corner, equal at both ends). Where a path switches
// the approximate distance may jump by its error (within 3 %, geodesic_field_test), so J is smooth
// only between switches.
TEST(GeodesicCost, GradientMatchesCentralFiniteDifferences) {
  int checked = 0, tried = 0;
  for (std::uint64_t seed = 4000; seed < 4016; ++seed) {
    SCOPED_TRACE(trace_of("map", seed));
    Rng rng(seed);
    const Grid grid = random_map(rng, seed % 3 != 2);
    if (grid.free_count() < 20) continue;
    const int levels = 1 + static_cast<int>(rng.below(2)), n = levels + static_cast<int>(rng.below(4));
    const CoverageProblem problem = random_geodesic_problem(grid, rng, levels, seed % 2 ? CostKind::squared : CostKind::travel_time, n);
    const auto p = free_points(grid, rng, n);
    const CoverageEvaluation ev = evaluate_coverage(problem, p);
    const double h = 1e-6 * grid.cell_size(0);
    for (int i = 0; i < n; ++i)
      for (int axis = 0; axis < 2; ++axis) {
        auto plus = p, minus = p;
        plus[static_cast<std::size_t>(i)][axis] += h;
        minus[static_cast<std::size_t>(i)][axis] -= h;
        if (!same_paths(grid, p, plus, levels) || !same_paths(grid, p, minus, levels)) continue;
        const double fd = (coverage_cost(problem, plus) - coverage_cost(problem, minus)) / (2 * h);
        // A jump deeper in a path (an intermediate root switching) makes the difference quotient grow
        // as 1/h: the same quotient at h/4 tells it apart from a slope.
        auto plus4 = p, minus4 = p;
        plus4[static_cast<std::size_t>(i)][axis] += h / 4;
        minus4[static_cast<std::size_t>(i)][axis] -= h / 4;
        const double fd4 = (coverage_cost(problem, plus4) - coverage_cost(problem, minus4)) / (h / 2);
        ++tried;
        if (std::abs(fd4 - fd) > 1e-3 * (1.0 + std::abs(fd))) continue;
        const double g = ev.gradient[static_cast<std::size_t>(i)][axis];
        EXPECT_NEAR(g, fd, 1e-4 * (1.0 + std::abs(fd))) << "uav " << i << " axis " << axis;
        ++checked;
      }
  }
  EXPECT_GT(checked, 20);
  EXPECT_GE(checked, 0.8 * tried) << "J jumped at too many of the positions tried";
  std::printf("geodesic gradient: %d of %d finite differences smooth and checked\n", checked, tried);
}

// The optimiser on the geodesic cost: J never rises, the final positions lie in free cells, and it
// ends below where it started.
TEST(GeodesicCost, OptimiserNeverRaisesTheCostAndStaysInFreeCells) {
  for (std::uint64_t seed = 5000; seed < 5010; ++seed) {
    SCOPED_TRACE(trace_of("map", seed));
    Rng rng(seed);
    const Grid grid = random_map(rng, true);
    if (grid.free_count() < 40) continue;
    const int levels = 1 + static_cast<int>(rng.below(3)), n = levels + 1 + static_cast<int>(rng.below(4));
    const CoverageProblem problem = random_geodesic_problem(grid, rng, levels, seed % 2 ? CostKind::squared : CostKind::travel_time, n);
    OptimiserOptions opt;
    opt.starts = 2;
    opt.max_iterations = 60;
    opt.seed = seed;
    const auto start = free_points(grid, rng, n);
    const CoverageResult r = descend_coverage(problem, start, opt);
    for (std::size_t k = 1; k < r.cost_history.size(); ++k)
      EXPECT_LE(r.cost_history[k], r.cost_history[k - 1]) << "iteration " << k;
    EXPECT_LT(r.cost, r.cost_history.front());
    for (const Vec3& q : r.positions) {
      const auto cell = grid.cell_of(q);
      ASSERT_TRUE(cell.has_value());
      EXPECT_FALSE(grid.blocked(grid.index((*cell)[0], (*cell)[1]))) << "position " << q.transpose();
    }
    EXPECT_NEAR(r.cost, coverage_cost(problem, r.positions), 1e-12 * r.cost);
  }
}

TEST(GeodesicCost, NeedsATwoDimensionalGrid) {
  const Grid line(1, {0, 0, 0}, {1, 0, 0}, {10, 1, 1});
  CoverageProblem p = make_coverage_problem(line, {std::vector<double>(10, 1.0)}, {1.0});
  p.distance = DistanceKind::geodesic;
  EXPECT_THROW(evaluate_coverage(p, {Vec3(0.5, 0, 0)}), std::invalid_argument);
}

// A wall with a door (scenarios/wall-door.yaml): the left room holds about a third of the demand.
// Geodesic coverage puts one UAV in it and two in the right room, each room covered from inside; the
// Euclidean optimum has a UAV beside the wall that owns a strip of the room behind it.
TEST(GeodesicCost, WallWithADoorGetsUavsOnBothSidesInProportion) {
  const Scenario sc = load_scenario(std::string(EVENTFLEET_SOURCE_DIR) + "/scenarios/wall-door.yaml");
  ASSERT_EQ(sc.distance, DistanceKind::geodesic);
  const CoverageProblem geo = make_coverage_problem(sc);
  const CoverageProblem euclid = with_distance(geo, DistanceKind::euclidean);
  const double wall_x = 6.0;
  std::vector<Vec3> start;
  for (const auto& v : sc.vehicles) start.push_back(v.start);
  OptimiserOptions opt;
  opt.seed = sc.seed;
  const CoverageResult g = optimise_coverage(geo, start, opt), e = optimise_coverage(euclid, start, opt);

  // The demand's share per room, and the share that a UAV in the other room owns under `problem`.
  const Grid& grid = geo.grid;
  auto left = [&](const Vec3& q) { return q.x() < wall_x; };
  double total = 0.0, left_mass = 0.0;
  for (std::size_t c = 0; c < grid.size(); ++c) {
    total += geo.density[0][c];
    if (left(grid.centre(c))) left_mass += geo.density[0][c];
  }
  auto across = [&](const CoverageProblem& problem, const std::vector<Vec3>& p) {
    const auto owner = responsibility_regions(problem, p).owner[0];
    double mass = 0.0;
    for (std::size_t c = 0; c < grid.size(); ++c)
      if (owner[c] >= 0 && grid.centre(c).y() < 5.0 && left(grid.centre(c)) != left(p[static_cast<std::size_t>(owner[c])]))
        mass += geo.density[0][c];
    return mass / total;
  };
  int g_left = 0;
  for (const Vec3& q : g.positions) g_left += left(q);
  const double g_across = across(geo, g.positions), e_across = across(euclid, e.positions);
  const double g_true = coverage_cost(geo, g.positions), e_true = coverage_cost(geo, e.positions);
  std::printf("wall and door: left room %.1f %% of the demand; geodesic: %d of 3 UAVs left, %.1f %% owned across the "
              "wall, mean travel time %.4f s; Euclidean optimum: %.1f %% owned across the wall, geodesic travel time %.4f s\n",
              100 * left_mass / total, g_left, 100 * g_across, g_true / total, 100 * e_across, e_true / total);
  EXPECT_NEAR(left_mass / total, 1.0 / 3.0, 0.02);
  EXPECT_EQ(g_left, 1) << "one UAV for the third of the demand in the left room";
  EXPECT_LT(g_across, 0.01);
  EXPECT_GT(e_across, 0.03);
  EXPECT_LT(g_true, e_true) << "the geodesic optimum serves the rooms faster than the Euclidean one";
}

// The mission's coarse re-coverage grid under the geodesic distance: a coarse cell is blocked where any
// fine cell is, so the wall stays shut except at its door, and every level keeps its total rate.
TEST(GeodesicCost, CoarseGridKeepsTheWallAndTheRates) {
  const Scenario sc = load_scenario(std::string(EVENTFLEET_SOURCE_DIR) + "/scenarios/wall-door.yaml");
  const CoverageProblem fine = make_coverage_problem(sc);
  const CoverageProblem coarse = coarsen(fine, 16);
  EXPECT_EQ(coarse.distance, DistanceKind::geodesic);
  ASSERT_EQ(coarse.grid.cells()[0], 24);  // a factor 2 at most, not the Euclidean 3
  ASSERT_EQ(coarse.grid.cells()[1], 12);
  for (std::size_t j = 0; j < fine.grid.size(); ++j) {
    if (!fine.grid.blocked(j)) continue;
    const auto cc = coarse.grid.cell_of(fine.grid.centre(j));
    ASSERT_TRUE(cc.has_value());
    EXPECT_TRUE(coarse.grid.blocked(coarse.grid.index((*cc)[0], (*cc)[1]))) << "fine cell " << j;
  }
  for (int m = 0; m < fine.levels(); ++m) {
    double f = 0.0, c = 0.0;
    for (double v : fine.density[static_cast<std::size_t>(m)]) f += v;
    for (std::size_t k = 0; k < coarse.grid.size(); ++k) {
      c += coarse.density[static_cast<std::size_t>(m)][k];
      if (coarse.grid.blocked(k)) {
        EXPECT_EQ(coarse.density[static_cast<std::size_t>(m)][k], 0.0) << "coarse cell " << k;
      }
    }
    EXPECT_NEAR(c, f, 1e-12 * f);
  }
  // Through the door: from (3, 1) to (9, 1) the way leads over the wall's top at y = 5.
  const GeodesicField field = geodesic_field(coarse.grid, Vec3(3, 1, 0));
  const auto target = coarse.grid.cell_of(Vec3(9, 1, 0));
  ASSERT_TRUE(target.has_value());
  const double d = field.distance[coarse.grid.index((*target)[0], (*target)[1])];
  const Vec3 c = coarse.grid.centre(coarse.grid.index((*target)[0], (*target)[1]));
  EXPECT_GT(d, (Vec3(5.5, 5, 0) - Vec3(3, 1, 0)).norm() + (c - Vec3(6.5, 5, 0)).norm()) << "the wall leaks";
  EXPECT_LT(d, 1e9);
}
