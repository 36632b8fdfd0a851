// The planner against the Moving AI benchmark's optimal lengths (outside data, shared/data/movingai):
// every query of every map, within the file's rounding (half a unit in the last decimal, plus 1e-9)
// plus the error of the files' own arithmetic. The files' lengths were summed in single precision:
// 926 of the 14 449 queries here miss the exact a + b sqrt(2) by more than the rounding allows, all on
// the long side of the file's value, by at most 1.2e-8 of the length (lak303d, query 587: exact
// 235.7645020, file 235.764). So each query may differ by rounding + 1e-9 + 2e-8 * length. A wrong path
// is off by far more: two octile lengths of paths under 10^4 steps differ by at least 3e-5.
// Release builds check every query with the default search (JPS) and every 200th with plain A* too.
// Debug and sanitizer builds, about 20 times slower, check every 16th query, and every 800th with plain A* too.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "core/movingai.hpp"
#include "individual/planning/grid_planner.hpp"
#include "reference.hpp"

namespace ef::planning {
namespace {

namespace fs = std::filesystem;

#ifdef NDEBUG
constexpr std::size_t kEvery = 1, kEveryAstar = 200, kEveryDijkstra = 200;
#else
constexpr std::size_t kEvery = 16, kEveryAstar = 800, kEveryDijkstra = 3200;
#endif

// True when `length` is a + b sqrt(2) for whole numbers a, b >= 0, to `tolerance`: the length of an
// 8-connected path of unit cells, as an exact octile length.
bool is_octile_length(double length, double tolerance) {
  const double root2 = std::sqrt(2.0);
  for (long b = 0; b * root2 <= length + tolerance; ++b) {
    const double a = std::round(length - b * root2);
    if (a >= 0.0 && std::abs(a + b * root2 - length) <= tolerance) return true;
  }
  return false;
}

struct BenchmarkFile {
  fs::path map, scen;
};

std::vector<BenchmarkFile> benchmark_files() {
  const fs::path root = fs::path(EVENTFLEET_SHARED_DATA) / "movingai";
  std::vector<BenchmarkFile> files;
  if (!fs::is_directory(root / "maps")) return files;
  for (const auto& set : fs::directory_iterator(root / "maps"))
    for (const auto& map : fs::directory_iterator(set.path())) {
      const fs::path scen = root / "scen" / set.path().filename() / (map.path().filename().string() + ".scen");
      if (fs::exists(scen)) files.push_back({map.path(), scen});
    }
  if (fs::is_directory(root / "mapf"))
    for (const auto& entry : fs::directory_iterator(root / "mapf"))
      if (entry.path().extension() == ".scen") files.push_back({root / "mapf" / "random-32-32-20.map", entry.path()});
  std::sort(files.begin(), files.end(), [](const auto& a, const auto& b) { return a.scen < b.scen; });
  return files;
}

TEST(MovingAi, EveryQueryMatchesTheOptimalLength) {
  const auto files = benchmark_files();
  if (files.empty()) GTEST_SKIP() << "Moving AI data not found under " << EVENTFLEET_SHARED_DATA << "/movingai";
  std::size_t checked = 0, dijkstra_checked = 0;
  for (const auto& file : files) {
    SCOPED_TRACE(file.scen.string());
    const MovingAiMap map = read_movingai_map(file.map);
    const auto queries = read_movingai_scen(file.scen);
    ASSERT_FALSE(queries.empty());
    GridPlanner planner(grid_from_movingai(map));
    ASSERT_TRUE(planner.jps_applicable());
    for (std::size_t i = 0; i < queries.size(); i += kEvery) {
      const ScenQuery& q = queries[i];
      ASSERT_EQ(q.width, map.width);
      ASSERT_EQ(q.height, map.height);
      const Cell start{q.start_x, q.start_y, 0}, goal{q.goal_x, q.goal_y, 0};
      const double tolerance = q.rounding + 1e-9 + 2e-8 * q.optimal_length;
      const auto length = planner.path_length(start, goal);
      ASSERT_TRUE(length.has_value()) << "query " << i;
      EXPECT_NEAR(*length, q.optimal_length, tolerance) << "query " << i;
      EXPECT_TRUE(is_octile_length(*length, 1e-9)) << "query " << i << ": " << *length;
      if (i % kEveryDijkstra == 0) {
        const Grid grid = grid_from_movingai(map);
        const auto distances = test::dijkstra(grid, {q.start_x, q.start_y, 0});
        EXPECT_NEAR(distances[grid.index(q.goal_x, q.goal_y, 0)], *length, 1e-9) << "Dijkstra, query " << i;
        ++dijkstra_checked;
      }
      if (i % kEveryAstar == 0) {
        const auto astar = planner.path_length(start, goal, SearchKind::astar);
        ASSERT_TRUE(astar.has_value());
        EXPECT_NEAR(*astar, *length, 1e-9) << "A* and JPS disagree on query " << i;
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 0u);
  EXPECT_GT(dijkstra_checked, 0u);
}

}  // namespace
}  // namespace ef::planning
