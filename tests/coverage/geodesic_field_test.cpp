// The geodesic propagation against an exact reference (geodesic_reference.hpp: Dijkstra on the
// visibility graph of every blocked square's corners, segment tests by clipping), plus closed forms: Euclidean without
// obstacles, the corner rule, walled-off pockets, and the gradient by finite differences.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/grid.hpp"
#include "core/rng.hpp"
#include "group/coverage/geodesic_field.hpp"
#include "geodesic_reference.hpp"

using namespace ef;
using namespace ef::coverage;
using namespace ef::coverage::geodesic_testing;

namespace {

// Per-cell relative error allowed against the exact distance. Measured: below 1 % on these 60 maps and
// 2.3 % at worst on 400 (docs/coverage.md); the coverage cost, a sum over cells, stays within 0.07 %.
constexpr double kBound = 0.03;

}  // namespace

TEST(GeodesicField, MatchesExactVisibilityGraphOnRandomMaps) {
  const int maps = 60;
  double worst = 0.0, worst_cost = 0.0;
  std::size_t compared = 0;
  for (int map = 0; map < maps; ++map) {
    const std::uint64_t seed = 1000 + static_cast<std::uint64_t>(map);
    std::string trace = "map seed ";
    trace += std::to_string(seed);
    SCOPED_TRACE(trace);
    Rng rng(seed);
    const Grid grid = random_map(rng, map % 4 != 3);
    if (grid.free_count() < 10) continue;
    const int n = 1 + static_cast<int>(rng.below(6)), per_cell = 1 + static_cast<int>(rng.below(3));
    std::vector<Vec3> sources;
    for (int i = 0; i < n; ++i) sources.push_back(random_free_point(grid, rng));

    const Reference ref(grid);
    std::vector<std::vector<double>> exact;
    for (const Vec3& p : sources) exact.push_back(ref.field(p));
    const GeodesicLabels labels = geodesic_nearest(grid, sources, per_cell);

    double cost = 0.0, cost_exact = 0.0;
    for (std::size_t c = 0; c < grid.size(); ++c) {
      // The exact M nearest: sort the sources by (exact distance, index).
      std::vector<std::pair<double, int>> ranked;
      for (int i = 0; i < n; ++i)
        if (exact[static_cast<std::size_t>(i)][c] < kInf) ranked.emplace_back(exact[static_cast<std::size_t>(i)][c], i);
      std::sort(ranked.begin(), ranked.end());
      const auto got = labels.at(c);
      for (int k = 0; k < per_cell; ++k) {
        const GeodesicLabel& label = got[static_cast<std::size_t>(k)];
        if (static_cast<std::size_t>(k) >= ranked.size()) {
          EXPECT_EQ(label.source, -1) << "cell " << c << " rank " << k << ": no source reaches it";
          EXPECT_EQ(label.distance, kInf);
          continue;
        }
        ASSERT_GE(label.source, 0) << "cell " << c << " rank " << k << " has no label";
        const double truth = exact[static_cast<std::size_t>(label.source)][c];
        ASSERT_LT(truth, kInf) << "cell " << c;
        // Every label is the length of a real path: never below the exact distance.
        EXPECT_GE(label.distance, truth * (1.0 - 1e-12)) << "cell " << c << " source " << label.source;
        const double rel = truth > 0.0 ? (label.distance - truth) / truth : 0.0;
        worst = std::max(worst, rel);
        EXPECT_LE(rel, kBound) << "cell " << c << " source " << label.source;
        ++compared;
        // The M-best order: the exact rank-k source, unless its distance ties within the bound.
        const auto [d_exact, i_exact] = ranked[static_cast<std::size_t>(k)];
        if (label.source != i_exact) {
          EXPECT_LE(std::abs(truth - d_exact), kBound * d_exact + 1e-12)
              << "cell " << c << " rank " << k << ": source " << label.source << " instead of " << i_exact;
        }
        const double w = 1.0 + static_cast<double>(c % 7);
        cost += w * label.distance * label.distance;
        cost_exact += w * d_exact * d_exact;
      }
    }
    if (cost_exact > 0.0) worst_cost = std::max(worst_cost, std::abs(cost - cost_exact) / cost_exact);
  }
  EXPECT_LE(worst_cost, 0.005);  // the spec's requirement on the coverage cost
  std::printf("geodesic vs exact: %zu labels on %d maps, max relative distance error %.3g, max relative cost error %.3g\n",
              compared, maps, worst, worst_cost);
}

namespace {

// Shortest 8-connected grid paths (straight steps the cell size, diagonal ones its diagonal, no corner
// cutting) from the source point through its own cell's centre: feasible paths, so an upper bound on
// the exact geodesic distance to every cell centre.
std::vector<double> grid_path_bound(const Grid& grid, const Vec3& source) {
  const int nx = grid.cells()[0], ny = grid.cells()[1];
  const double hx = grid.cell_size(0), hy = grid.cell_size(1), hd = std::hypot(hx, hy);
  std::vector<double> dist(grid.size(), kInf);
  const auto start = grid.cell_of(source);
  const std::size_t s = grid.index((*start)[0], (*start)[1]);
  dist[s] = (source - grid.centre(s)).norm();
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  heap.push({dist[s], s});
  const auto free_at = [&](int i, int j) { return i >= 0 && j >= 0 && i < nx && j < ny && !grid.blocked(grid.index(i, j)); };
  while (!heap.empty()) {
    const auto [d, c] = heap.top();
    heap.pop();
    if (d > dist[c]) continue;
    const int i = static_cast<int>(c % static_cast<std::size_t>(nx)), j = static_cast<int>(c / static_cast<std::size_t>(nx));
    for (int ey = -1; ey <= 1; ++ey)
      for (int ex = -1; ex <= 1; ++ex) {
        if ((ex == 0 && ey == 0) || !free_at(i + ex, j + ey)) continue;
        if (ex != 0 && ey != 0 && (!free_at(i + ex, j) || !free_at(i, j + ey))) continue;
        const double step = ex == 0 ? hy : (ey == 0 ? hx : hd);
        const std::size_t to = grid.index(i + ex, j + ey);
        if (d + step < dist[to]) {
          dist[to] = d + step;
          heap.push({dist[to], to});
        }
      }
  }
  return dist;
}

}  // namespace

// Maps of 150 to 200 cells a side, where the propagation's shortcuts (cells labelled at once from the
// Euclidean nearest they see, sight proven for whole tiles) carry most of the work, against bounds
// that need no exact reference: no label below the straight line or above 1 + kBound times a feasible
// grid path, exact sight (Sight, the reference's segment test) for every label that claims the source
// sees the cell, and the Euclidean nearest, exactly, wherever a cell sees them.
TEST(GeodesicField, LargeMapsKeepTheBoundsAndTheExactSight) {
  for (int map = 0; map < 3; ++map) {
    const std::uint64_t seed = 7100 + static_cast<std::uint64_t>(map);
    std::string trace = "map seed ";
    trace += std::to_string(seed);
    SCOPED_TRACE(trace);
    Rng rng(seed);
    const int nx = 150 + static_cast<int>(rng.below(51)), ny = 150 + static_cast<int>(rng.below(51));
    Grid grid(2, {0, 0, 0}, {rng.uniform(5.0, 12.0), rng.uniform(5.0, 12.0), 0}, {nx, ny, 1});
    const int boxes = 8 + static_cast<int>(rng.below(20));
    for (int b = 0; b < boxes; ++b) {
      const int i = static_cast<int>(rng.below(static_cast<std::uint64_t>(nx))), j = static_cast<int>(rng.below(static_cast<std::uint64_t>(ny)));
      const int w = 1 + static_cast<int>(rng.below(25)), h = 1 + static_cast<int>(rng.below(25));
      for (int y = j; y < std::min(j + h, ny); ++y)
        for (int x = i; x < std::min(i + w, nx); ++x) grid.set_blocked(grid.index(x, y), true);
    }
    for (int p = 0; p < 20; ++p) {  // squares touching only at a corner
      const int i = static_cast<int>(rng.below(static_cast<std::uint64_t>(nx - 1))), j = static_cast<int>(rng.below(static_cast<std::uint64_t>(ny - 1)));
      grid.set_blocked(grid.index(i, j), true);
      grid.set_blocked(grid.index(i + 1, j + 1), true);
    }
    const int n = 6 + static_cast<int>(rng.below(25)), per_cell = 3;
    std::vector<Vec3> sources;
    for (int i = 0; i < n; ++i) sources.push_back(random_free_point(grid, rng));
    const GeodesicLabels labels = geodesic_nearest(grid, sources, per_cell);
    const Sight sight(grid);
    std::vector<std::vector<double>> bound;
    for (const Vec3& p : sources) bound.push_back(grid_path_bound(grid, p));

    std::size_t direct = 0, sight_checked = 0, euclid_checked = 0;
    for (std::size_t c = 0; c < grid.size(); ++c) {
      if (grid.blocked(c)) continue;
      const auto got = labels.at(c);
      std::vector<double> upper;  // the grid-path bounds, sorted: the m-th label is at most the m-th
      for (int i = 0; i < n; ++i) upper.push_back(bound[static_cast<std::size_t>(i)][c]);
      std::sort(upper.begin(), upper.end());
      for (int k = 0; k < per_cell; ++k) {
        const GeodesicLabel& label = got[static_cast<std::size_t>(k)];
        if (upper[static_cast<std::size_t>(k)] == kInf) continue;  // fewer than k + 1 sources reach it
        ASSERT_GE(label.source, 0) << "cell " << c << " rank " << k << " is reachable but has no label";
        const Vec3& p = sources[static_cast<std::size_t>(label.source)];
        const double straight = (p - grid.centre(c)).norm();
        EXPECT_GE(label.distance, straight * (1.0 - 1e-12)) << "cell " << c << " rank " << k;
        EXPECT_LE(label.distance, upper[static_cast<std::size_t>(k)] * (1.0 + kBound)) << "cell " << c << " rank " << k;
        if (label.first_hop != -1) continue;
        ++direct;
        // A label that says the source sees the cell: check it exactly on every 7th.
        if ((c + static_cast<std::size_t>(k)) % 7 != 0) continue;
        ++sight_checked;
        EXPECT_TRUE(sight.sight(sight.to_cells(p), sight.centre(c))) << "cell " << c << " source " << label.source;
        EXPECT_NEAR(label.distance, straight, 1e-12 * (1.0 + straight)) << "cell " << c;
      }
      // On every 11th cell: if it sees its per_cell Euclidean-nearest sources, they are its labels.
      if (c % 11 != 0) continue;
      std::vector<std::pair<double, int>> ranked;
      for (int i = 0; i < n; ++i) ranked.emplace_back((sources[static_cast<std::size_t>(i)] - grid.centre(c)).norm(), i);
      std::sort(ranked.begin(), ranked.end());
      bool sees_all = true;
      for (int k = 0; k < per_cell && sees_all; ++k)
        sees_all = sight.sight(sight.to_cells(sources[static_cast<std::size_t>(ranked[static_cast<std::size_t>(k)].second)]), sight.centre(c));
      if (!sees_all) continue;
      ++euclid_checked;
      for (int k = 0; k < per_cell; ++k) {
        EXPECT_EQ(got[static_cast<std::size_t>(k)].source, ranked[static_cast<std::size_t>(k)].second) << "cell " << c << " rank " << k;
        EXPECT_NEAR(got[static_cast<std::size_t>(k)].distance, ranked[static_cast<std::size_t>(k)].first, 1e-12 * (1.0 + ranked[static_cast<std::size_t>(k)].first));
      }
    }
    std::printf("large map %d x %d, %d sources, %d boxes: %zu direct labels, %zu checked by exact sight, %zu cells checked against the Euclidean nearest\n",
                nx, ny, n, boxes, direct, sight_checked, euclid_checked);
    EXPECT_GT(sight_checked, 1000u);
    EXPECT_GT(euclid_checked, 500u);
  }
}

TEST(GeodesicField, EqualsEuclideanWithoutObstacles) {
  Rng rng(17);
  for (int rep = 0; rep < 4; ++rep) {
    const Grid grid = open_grid(20 + 13 * rep, 17 + 9 * rep, 3.0 + rep, 2.0 + 0.5 * rep);
    std::vector<Vec3> sources;
    for (int i = 0; i < 6; ++i) sources.push_back(random_free_point(grid, rng));
    sources.push_back(grid.centre(grid.index(3, 4)));  // exactly on a centre and on a grid line
    sources.push_back(Vec3(grid.lo()[0] + 5 * grid.cell_size(0), grid.centre(0).y(), 0.0));
    const int per_cell = 3;
    const GeodesicLabels labels = geodesic_nearest(grid, sources, per_cell);
    for (std::size_t c = 0; c < grid.size(); ++c) {
      std::vector<std::pair<double, int>> ranked;
      for (std::size_t i = 0; i < sources.size(); ++i) ranked.emplace_back((sources[i] - grid.centre(c)).norm(), static_cast<int>(i));
      std::sort(ranked.begin(), ranked.end());
      for (int k = 0; k < per_cell; ++k) {
        const GeodesicLabel& label = labels.at(c)[static_cast<std::size_t>(k)];
        ASSERT_GE(label.source, 0);
        EXPECT_NEAR(label.distance, ranked[static_cast<std::size_t>(k)].first, 1e-12 * (1.0 + ranked[static_cast<std::size_t>(k)].first))
            << "cell " << c << " rank " << k;
        const Vec3 expect = (sources[static_cast<std::size_t>(label.source)] - grid.centre(c)).normalized();
        EXPECT_LE((labels.gradient(c, label) - expect).norm(), 1e-12) << "cell " << c;
      }
    }
  }
}

// A diagonal chain of squares that touch only at their corners splits the square domain in two.
TEST(GeodesicField, CannotPassBetweenSquaresTouchingAtACorner) {
  const int cells = 16;
  Grid grid = open_grid(cells, cells, 4.0, 4.0);
  for (int k = 0; k < cells; ++k) grid.set_blocked(grid.index(k, k), true);
  const Vec3 source = grid.centre(grid.index(12, 3));
  const GeodesicField field = geodesic_field(grid, source);
  for (int j = 0; j < cells; ++j)
    for (int i = 0; i < cells; ++i) {
      const std::size_t c = grid.index(i, j);
      if (i > j) {
        EXPECT_LT(field.distance[c], kInf) << i << "," << j;
      } else {
        EXPECT_EQ(field.distance[c], kInf) << i << "," << j;
      }
    }
  // A wall (row 5) with a real gap at column 8 and, at column 4, a notch whose squares (3,5)-(4,4) and
  // (4,4)-(5,5) touch only at corners: paths from below must go round through the gap.
  Grid wall = open_grid(10, 10, 1.0, 1.0);
  for (int i = 0; i < 10; ++i)
    if (i != 8 && i != 4) wall.set_blocked(wall.index(i, 5), true);
  wall.set_blocked(wall.index(4, 4), true);
  const Reference ref(wall);
  const Vec3 below(0.45, 0.2, 0.0);
  const auto exact = ref.field(below);
  const GeodesicField through = geodesic_field(wall, below);
  for (std::size_t c = 0; c < wall.size(); ++c) {
    if (exact[c] == kInf) {
      EXPECT_EQ(through.distance[c], kInf) << c;
    } else {
      EXPECT_GE(through.distance[c], exact[c] * (1 - 1e-12)) << c;
      EXPECT_LE(through.distance[c], exact[c] * (1 + kBound)) << c;
    }
  }
}

TEST(GeodesicField, WalledOffPocketIsUnreachableAndUnlabelled) {
  Grid grid = open_grid(20, 20, 2.0, 2.0);
  for (int k = 5; k <= 12; ++k) {  // a closed ring of squares from (5,5) to (12,12)
    grid.set_blocked(grid.index(k, 5), true);
    grid.set_blocked(grid.index(k, 12), true);
    grid.set_blocked(grid.index(5, k), true);
    grid.set_blocked(grid.index(12, k), true);
  }
  const std::vector<Vec3> sources = {Vec3(0.1, 0.1, 0), Vec3(1.9, 0.3, 0), Vec3(0.3, 1.8, 0)};
  const GeodesicLabels labels = geodesic_nearest(grid, sources, 2);
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 20; ++i) {
      const std::size_t c = grid.index(i, j);
      const bool inside = i > 5 && i < 12 && j > 5 && j < 12;
      for (const GeodesicLabel& label : labels.at(c)) {
        if (inside || grid.blocked(c)) {
          EXPECT_EQ(label.source, -1) << i << "," << j;
          EXPECT_EQ(label.distance, kInf) << i << "," << j;
        } else {
          EXPECT_GE(label.source, 0) << i << "," << j;
        }
      }
    }
  // The same pocket seen from a source inside it: everything outside is unreachable.
  const GeodesicField field = geodesic_field(grid, Vec3(0.85, 0.85, 0));
  for (std::size_t c = 0; c < grid.size(); ++c) {
    const auto [i, j, k] = grid.coords(c);
    const bool inside = i > 5 && i < 12 && j > 5 && j < 12;
    EXPECT_EQ(field.distance[c] < kInf, inside) << i << "," << j;
  }
}

// d distance / d p is the unit vector along the first leg; check it by central differences of the
// single-source field where the first leg does not switch within the step.
TEST(GeodesicField, GradientMatchesCentralFiniteDifferences) {
  Rng rng(23);
  std::size_t checked = 0;
  for (int map = 0; map < 12; ++map) {
    std::string trace = "map ";
    trace += std::to_string(map);
    SCOPED_TRACE(trace);
    const Grid grid = random_map(rng, map % 3 != 2);
    if (grid.free_count() < 10) continue;
    const Vec3 p = random_free_point(grid, rng);
    const GeodesicLabels at_p = geodesic_nearest(grid, {p}, 1);
    const double step = 1e-6 * grid.cell_size(0);
    for (int axis = 0; axis < 2; ++axis) {
      Vec3 plus = p, minus = p;
      plus[axis] += step;
      minus[axis] -= step;
      const GeodesicLabels lp = geodesic_nearest(grid, {plus}, 1), lm = geodesic_nearest(grid, {minus}, 1);
      for (std::size_t c = 0; c < grid.size(); ++c) {
        const GeodesicLabel &a = at_p.at(c)[0], &b = lp.at(c)[0], &e = lm.at(c)[0];
        if (a.source < 0) continue;
        if ((lp.first_point(c, b) - at_p.first_point(c, a)).norm() > 0 || (lm.first_point(c, e) - at_p.first_point(c, a)).norm() > 0)
          continue;  // the first leg switches here
        const double fd = (b.distance - e.distance) / (2 * step);
        EXPECT_NEAR(at_p.gradient(c, a)[axis], fd, 1e-5) << "cell " << c << " axis " << axis;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 1000u);
}

// A workspace kept between calls gives every time what a fresh call gives, bit for bit: other sources,
// other counts (so other slot counts), other label counts, and a second grid in between (which makes
// it rebuild, and then rebuild again for the first).
TEST(GeodesicField, WorkspaceReusedGivesWhatAFreshCallGives) {
  Rng rng(4242);
  const Grid a = random_map(rng, true), b = random_map(rng, false);
  GeodesicWorkspace workspace;
  for (int call = 0; call < 24; ++call) {
    std::string trace = "call ";
    trace += std::to_string(call);
    SCOPED_TRACE(trace);
    const Grid& grid = call % 5 == 3 ? b : a;
    if (grid.free_count() < 10) continue;
    const int n = 1 + static_cast<int>(rng.below(7)), per_cell = 1 + static_cast<int>(rng.below(3));
    std::vector<Vec3> sources;
    for (int i = 0; i < n; ++i) sources.push_back(random_free_point(grid, rng));
    const GeodesicLabels fresh = geodesic_nearest(grid, sources, per_cell);
    const GeodesicLabels& kept = workspace.nearest(grid, sources, per_cell);
    ASSERT_EQ(kept.cells(), fresh.cells());
    ASSERT_EQ(kept.per_cell(), per_cell);
    for (std::size_t c = 0; c < grid.size(); ++c)
      for (int k = 0; k < per_cell; ++k) {
        const GeodesicLabel& x = kept.at(c)[static_cast<std::size_t>(k)];
        const GeodesicLabel& y = fresh.at(c)[static_cast<std::size_t>(k)];
        ASSERT_EQ(x.source, y.source) << "cell " << c << " rank " << k;
        ASSERT_EQ(x.first_hop, y.first_hop) << "cell " << c << " rank " << k;
        ASSERT_TRUE(x.distance == y.distance || (std::isinf(x.distance) && std::isinf(y.distance))) << "cell " << c;
      }
  }
  EXPECT_GT(workspace.bytes(), 0u);
}

TEST(GeodesicField, RejectsWhatItCannotAnswer) {
  const Grid line(1, {0, 0, 0}, {1, 0, 0}, {10, 1, 1});
  EXPECT_THROW(geodesic_nearest(line, {Vec3(0.5, 0, 0)}, 1), std::invalid_argument);
  const Grid cube(3, {0, 0, 0}, {1, 1, 1}, {4, 4, 4});
  EXPECT_THROW(geodesic_nearest(cube, {Vec3(0.5, 0.5, 0.5)}, 1), std::invalid_argument);
  Grid grid = open_grid(4, 4, 1.0, 1.0);
  grid.set_blocked(grid.index(1, 1), true);
  EXPECT_THROW(geodesic_nearest(grid, {Vec3(0.3, 0.3, 0)}, 1), std::invalid_argument);   // inside a blocked square
  EXPECT_THROW(geodesic_nearest(grid, {Vec3(1.5, 0.3, 0)}, 1), std::invalid_argument);   // outside the domain
  EXPECT_THROW(geodesic_nearest(grid, {Vec3(0.1, 0.1, 0)}, 0), std::invalid_argument);   // no labels asked
  EXPECT_NO_THROW(geodesic_nearest(grid, {Vec3(0.25, 0.4, 0)}, 1));                       // on its side: free
}
