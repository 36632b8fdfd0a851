// The grown field (FieldSearch) against the whole field (TravelField), bit for bit, and the grid's
// connected parts against the whole field's finite cells.
#include <gtest/gtest.h>

#include <memory>

#include "core/rng.hpp"
#include "individual/planning/field_search.hpp"
#include "individual/planning/grid_components.hpp"
#include "individual/planning/travel_field.hpp"

using namespace ef;
using namespace ef::planning;

namespace {

// Random boxes on a grid, some of them walls across it, so that parts are cut off.
Grid random_grid(Rng& rng, int dims) {
  const int nz = dims == 3 ? 8 : 1;
  Grid grid(dims, {0, 0, 0}, {8, 6, dims == 3 ? 2.0 : 0.0}, {40, 30, nz});
  const int boxes = 2 + static_cast<int>(rng.below(6));
  for (int b = 0; b < boxes; ++b) {
    const double x = rng.uniform(0, 8), y = rng.uniform(0, 6);
    const bool wall = rng.below(3) == 0;
    const double w = wall ? 0.3 : rng.uniform(0.2, 2.0), h = wall ? 6.5 : rng.uniform(0.2, 2.0);
    grid.block_box({Vec3(x, wall ? -0.1 : y, -1), Vec3(x + w, wall ? 6.1 : y + h, 3)});
  }
  return grid;
}

std::size_t random_free(Rng& rng, const Grid& grid) {
  std::size_t a;
  do a = rng.below(grid.size()); while (grid.blocked(a));
  return a;
}

}  // namespace

TEST(FieldSearch, GrownFieldEqualsWholeFieldBitForBit) {
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    Rng rng(seed);
    const int dims = seed % 4 == 0 ? 3 : 2;
    const Grid grid = random_grid(rng, dims);
    if (grid.free_count() == 0) continue;
    TravelField whole(grid);
    auto graph = std::make_shared<const GridGraph>(grid);
    const std::size_t source = random_free(rng, grid);
    const std::vector<double> d = whole.compute(source);
    FieldSearch search(graph, source);
    // Grow to a random radius, check, then settle the rest one by one, in non-decreasing distance.
    const double radius = rng.uniform(0.0, 6.0);
    search.grow_to(radius);
    for (std::size_t c = 0; c < grid.size(); ++c) {
      if (d[c] <= radius) {
        ASSERT_TRUE(search.settled(c)) << "seed " << seed << " cell " << c;
        ASSERT_EQ(search.distance(c), d[c]) << "seed " << seed << " cell " << c;
      } else {
        ASSERT_FALSE(search.settled(c)) << "seed " << seed << " cell " << c;
        ASSERT_EQ(search.distance(c), unreachable);
      }
    }
    EXPECT_GT(search.frontier(), radius) << "seed " << seed;
    double last = radius;
    std::size_t settled = search.settled_count();
    while (true) {
      const std::size_t c = search.settle_next();
      if (c == grid.size()) break;
      ++settled;
      ASSERT_GE(search.distance(c), last) << "seed " << seed;
      last = search.distance(c);
    }
    EXPECT_TRUE(search.complete());
    search.grow_to(unreachable);  // a complete search grows no further, and returns
    std::size_t finite = 0;
    for (std::size_t c = 0; c < grid.size(); ++c) {
      ASSERT_EQ(search.distance(c), d[c]) << "seed " << seed << " cell " << c;  // inf == inf too
      finite += d[c] < unreachable ? 1 : 0;
    }
    EXPECT_EQ(settled, finite) << "seed " << seed;
    EXPECT_EQ(search.settled_count(), finite) << "seed " << seed;
  }
}

TEST(FieldSearch, BlockedOrMissingSourceIsEmpty) {
  Grid grid(2, {0, 0, 0}, {2, 2, 0}, {4, 4, 1});
  grid.block_box({Vec3(0, 0, 0), Vec3(0.5, 0.5, 0)});
  ASSERT_TRUE(grid.blocked(0));
  auto graph = std::make_shared<const GridGraph>(grid);
  for (std::size_t source : {std::size_t{0}, grid.size()}) {
    FieldSearch search(graph, source);
    EXPECT_TRUE(search.complete());
    EXPECT_EQ(search.settle_next(), grid.size());
    EXPECT_EQ(search.distance(1), unreachable);
  }
}

TEST(GridComponents, JoinedExactlyWhereTheWholeFieldIsFinite) {
  int split = 0;  // grids cut into several parts (the check must see some)
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    Rng rng(seed);
    const Grid grid = random_grid(rng, seed % 4 == 0 ? 3 : 2);
    if (grid.free_count() == 0) continue;
    TravelField whole(grid);
    const GridComponents parts{GridGraph(grid)};
    for (int q = 0; q < 4; ++q) {
      const std::size_t source = random_free(rng, grid);
      const auto& d = whole.compute(source);
      for (std::size_t c = 0; c < grid.size(); ++c)
        ASSERT_EQ(parts.joined(source, c), d[c] < unreachable) << "seed " << seed << " cell " << c;
    }
    EXPECT_FALSE(parts.joined(0, grid.size()));
    split += parts.count() > 1 ? 1 : 0;
  }
  EXPECT_GE(split, 5);
}
