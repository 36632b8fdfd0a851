// The grid graph against brute force: its moves against every offset of {-1, 0, 1}^dims, the corner
// rule against the bounding boxes spelled out cell by cell, the nearest free cell against a scan.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <string>

#include <fmt/format.h>

#include "core/grid_graph.hpp"
#include "core/rng.hpp"

using namespace ef;

namespace {

// An anisotropic grid of `dims` dimensions, a few cells a side.
Grid odd_grid(int dims) {
  const std::array<int, 3> cells{dims >= 1 ? 7 : 1, dims >= 2 ? 5 : 1, dims >= 3 ? 4 : 1};
  const std::array<double, 3> hi{3.5, dims >= 2 ? 2.0 : 0.0, dims >= 3 ? 1.2 : 0.0};
  return Grid(dims, {0, 0, 0}, hi, cells);
}

void block_randomly(Grid& grid, Rng& rng, double fraction) {
  for (std::size_t i = 0; i < grid.size(); ++i) grid.set_blocked(i, rng.uniform() < fraction);
}

bool inside(const Grid& grid, const Cell& c) {
  for (std::size_t d = 0; d < 3; ++d)
    if (c[d] < 0 || c[d] >= grid.cells()[d]) return false;
  return true;
}

bool is_free(const Grid& grid, const Cell& c) { return !grid.blocked(grid.index(c[0], c[1], c[2])); }

// The corner rule spelled out: every cell c + s with s_d in {0, offset_d} but c itself is free.
bool brute_allowed(const Grid& grid, const Cell& from, const Cell& offset) {
  const Cell to{from[0] + offset[0], from[1] + offset[1], from[2] + offset[2]};
  if (!inside(grid, to)) return false;
  for (int sx = 0; sx <= 1; ++sx)
    for (int sy = 0; sy <= 1; ++sy)
      for (int sz = 0; sz <= 1; ++sz) {
        if ((sx && !offset[0]) || (sy && !offset[1]) || (sz && !offset[2])) continue;
        if (!sx && !sy && !sz) continue;
        if (!is_free(grid, {from[0] + sx * offset[0], from[1] + sy * offset[1], from[2] + sz * offset[2]})) return false;
      }
  return true;
}

std::size_t brute_nearest(const Grid& grid, const Vec3& p) {
  if (const auto c = grid.cell_of(p); c && is_free(grid, *c)) return grid.index((*c)[0], (*c)[1], (*c)[2]);
  std::size_t best = grid.size();
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < grid.size(); ++i) {
    if (grid.blocked(i)) continue;
    double d = 0.0;
    for (int k = 0; k < grid.dims(); ++k) d += (grid.centre(i)[k] - p[k]) * (grid.centre(i)[k] - p[k]);
    if (d < best_d) best_d = d, best = i;  // strict: the lowest index wins a tie
  }
  return best;
}

std::string text(const Vec3& p) { return fmt::format("({:.17g}, {:.17g}, {:.17g})", p[0], p[1], p[2]); }

}  // namespace

TEST(GridGraph, MovesAreEveryUnitOffsetWithTheirLengthsAndBoxes) {
  for (int dims = 1; dims <= 3; ++dims) {
    const Grid grid = odd_grid(dims);
    const GridGraph graph(grid);
    std::set<Cell> expected;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          if ((dims < 2 && dy) || (dims < 3 && dz) || (!dx && !dy && !dz)) continue;
          expected.insert({dx, dy, dz});
        }
    ASSERT_EQ(graph.moves().size(), dims == 1 ? 2u : dims == 2 ? 8u : 26u) << "dims " << dims;
    std::set<Cell> seen;
    for (const GridMove& m : graph.moves()) {
      seen.insert(m.offset);
      double sq = 0.0;
      int axes = 0, moving = 0;
      for (int d = 0; d < 3; ++d)
        if (m.offset[static_cast<std::size_t>(d)]) {
          sq += grid.cell_size(d) * grid.cell_size(d);
          axes |= 1 << d;
          ++moving;
        }
      EXPECT_EQ(m.axes, axes);
      EXPECT_NEAR(m.length, std::sqrt(sq), 1e-15);
      EXPECT_EQ(m.length, graph.step_length(m.axes));
      const Cell to = m.offset;
      EXPECT_EQ(graph.step_length(Cell{0, 0, 0}, to), m.length);
      // The bounding box has 2^moving cells; the corners are all of them but source and target.
      std::set<Cell> box;
      for (int sx = 0; sx <= (m.offset[0] != 0); ++sx)
        for (int sy = 0; sy <= (m.offset[1] != 0); ++sy)
          for (int sz = 0; sz <= (m.offset[2] != 0); ++sz) box.insert({sx * m.offset[0], sy * m.offset[1], sz * m.offset[2]});
      box.erase({0, 0, 0});
      box.erase(m.offset);
      ASSERT_EQ(m.corner_count, (1 << moving) - 2);
      const std::set<Cell> corners(m.corners.begin(), m.corners.begin() + m.corner_count);
      EXPECT_EQ(corners, box);
    }
    EXPECT_EQ(seen, expected) << "dims " << dims;
    // x fastest, then y, then z.
    for (std::size_t i = 1; i < graph.moves().size(); ++i) {
      const Cell& a = graph.moves()[i - 1].offset;
      const Cell& b = graph.moves()[i].offset;
      EXPECT_LT((Cell{a[2], a[1], a[0]}), (Cell{b[2], b[1], b[0]}));
    }
  }
}

TEST(GridGraph, CornerRuleMatchesTheBoundingBoxAndIsSymmetric) {
  for (int dims = 1; dims <= 3; ++dims) {
    const std::uint64_t seed = 100 + static_cast<std::uint64_t>(dims);
    Rng rng(seed);
    Grid grid = odd_grid(dims);
    block_randomly(grid, rng, 0.3);
    const GridGraph graph(grid);
    int allowed = 0, refused = 0;
    for (std::size_t i = 0; i < grid.size(); ++i) {
      if (grid.blocked(i)) continue;
      const Cell from = grid.coords(i);
      for (const GridMove& m : graph.moves()) {
        const bool expect = brute_allowed(grid, from, m.offset);
        ASSERT_EQ(graph.allowed(from, m), expect)
            << "seed " << seed << " dims " << dims << " cell " << i << " move " << m.offset[0] << "," << m.offset[1] << "," << m.offset[2];
        (expect ? allowed : refused)++;
        if (!expect) continue;
        EXPECT_TRUE(step_clear(grid, from, m.offset));
        const Cell to{from[0] + m.offset[0], from[1] + m.offset[1], from[2] + m.offset[2]};
        const Cell back{-m.offset[0], -m.offset[1], -m.offset[2]};
        EXPECT_TRUE(brute_allowed(grid, to, back)) << "the graph must be symmetric";
      }
    }
    EXPECT_GT(allowed, 0);
    EXPECT_GT(refused, 0);
  }
}

TEST(GridGraph, NoCornerCutting) {
  Grid grid(2, {0, 0, 0}, {3, 3, 0}, {3, 3, 1});
  grid.set_blocked(grid.index(1, 0), true);  // beside the diagonal (0,0) -> (1,1)
  const GridGraph graph(grid);
  for (const GridMove& m : graph.moves()) {
    if (m.offset == Cell{1, 1, 0}) {
      EXPECT_FALSE(graph.allowed({0, 0, 0}, m));
    } else if (m.offset == Cell{0, 1, 0}) {
      EXPECT_TRUE(graph.allowed({0, 0, 0}, m));
    } else if (m.offset == Cell{-1, 0, 0}) {
      EXPECT_FALSE(graph.allowed({0, 0, 0}, m));  // off the grid
    }
  }
  EXPECT_FALSE(step_clear(grid, {0, 0, 0}, {1, 1, 0}));
  EXPECT_TRUE(step_clear(grid, {0, 1, 0}, {1, 1, 0}));
}

TEST(GridGraph, NearestFreeCellMatchesAScan) {
  for (int dims = 1; dims <= 3; ++dims) {
    for (int trial = 0; trial < 20; ++trial) {
      const std::uint64_t seed = 1000 * static_cast<std::uint64_t>(dims) + static_cast<std::uint64_t>(trial);
      Rng rng(seed);
      Grid grid = odd_grid(dims);
      block_randomly(grid, rng, trial % 4 == 3 ? 0.95 : 0.6);
      for (int k = 0; k < 50; ++k) {
        Vec3 p = Vec3::Zero();
        for (int d = 0; d < dims; ++d) {
          const double lo = grid.lo()[static_cast<std::size_t>(d)], hi = grid.hi()[static_cast<std::size_t>(d)];
          // Mostly inside; some on cell boundaries (exact ties), some outside.
          const int kind = static_cast<int>(rng.below(4));
          if (kind == 0)
            p[d] = lo + grid.cell_size(d) * static_cast<double>(rng.below(static_cast<std::size_t>(grid.cells()[static_cast<std::size_t>(d)]) + 1));
          else if (kind == 1)
            p[d] = rng.uniform(lo - 1.0, hi + 1.0);
          else
            p[d] = rng.uniform(lo, hi);
        }
        ASSERT_EQ(nearest_free_cell(grid, p), brute_nearest(grid, p)) << "seed " << seed << " dims " << dims << " p " << text(p);
        EXPECT_EQ(GridGraph(grid).nearest_free_cell(p), brute_nearest(grid, p));
      }
    }
  }
}

TEST(GridGraph, NearestFreeCellTiesGoToTheLowestIndex) {
  // A point on the corner of four blocked cells, free cells around them at equal distance.
  Grid grid(2, {0, 0, 0}, {6, 6, 0}, {6, 6, 1});
  grid.block_box({Vec3(1.5, 1.5, 0), Vec3(4.5, 4.5, 0)});
  const std::size_t got = nearest_free_cell(grid, Vec3(3, 3, 0));
  EXPECT_EQ(got, brute_nearest(grid, Vec3(3, 3, 0)));
  EXPECT_EQ(grid.coords(got), (Cell{2, 0, 0}));  // of the eight centres 2.5 / 0.5 away, the first
  // No free cell at all.
  Grid full(1, {0, 0, 0}, {3, 0, 0}, {3, 1, 1});
  for (std::size_t i = 0; i < full.size(); ++i) full.set_blocked(i, true);
  EXPECT_EQ(nearest_free_cell(full, Vec3(1, 0, 0)), full.size());
  EXPECT_EQ(nearest_free_cell(full, Vec3(-1, 0, 0)), full.size());
}
