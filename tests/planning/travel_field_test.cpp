// The travel field (Dijkstra over the grid graph) against the planner's A* path lengths.
#include <gtest/gtest.h>

#include "core/rng.hpp"
#include "individual/planning/grid_planner.hpp"
#include "individual/planning/travel_field.hpp"

using namespace ef;
using namespace ef::planning;

TEST(TravelField, EqualsPlannerPathLengths) {
  Grid grid(2, {0, 0, 0}, {10, 10, 0}, {50, 50, 1});
  grid.block_box({Vec3(2, 1, 0), Vec3(3, 8, 0)});
  grid.block_box({Vec3(5, 3, 0), Vec3(9, 4, 0)});
  TravelField field(grid);
  GridPlanner planner(grid);
  Rng rng(3);
  for (int q = 0; q < 30; ++q) {
    std::size_t a, b;
    do a = rng.below(grid.size()); while (grid.blocked(a));
    do b = rng.below(grid.size()); while (grid.blocked(b));
    const auto& d = field.compute(a);
    const auto len = planner.path_length(grid.coords(a), grid.coords(b), SearchKind::astar);
    ASSERT_TRUE(len.has_value());
    EXPECT_NEAR(d[b], *len, 1e-9);
    EXPECT_GE(d[b] + 1e-12, (grid.centre(a) - grid.centre(b)).norm());  // never shorter than the line
  }
}
