// Event Handling's building blocks against independent references: brute-force assignment, the chord
// formula of the slots, and the separation invariant.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/rng.hpp"
#include "group/dispatch/assignment.hpp"
#include "group/dispatch/event_handling.hpp"
#include "group/dispatch/slots.hpp"

using namespace ef;
using namespace ef::dispatch;

namespace {

// Every injective map of columns to rows: the smallest (max, sum) pair, lexicographically.
std::pair<double, double> brute_force(const std::vector<std::vector<double>>& cost) {
  const std::size_t rows = cost.size(), cols = cost[0].size();
  std::vector<std::size_t> perm(rows);
  std::iota(perm.begin(), perm.end(), 0);
  std::pair<double, double> best{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  do {
    double mx = 0.0, sum = 0.0;
    for (std::size_t c = 0; c < cols; ++c) {
      mx = std::max(mx, cost[perm[c]][c]);
      sum += cost[perm[c]][c];
    }
    if (mx < best.first || (mx == best.first && sum < best.second)) best = {mx, sum};
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

// Kuhn's augmenting paths, written plainly: can every column get its own row among pairs <= limit?
bool kuhn_perfect(const std::vector<std::vector<double>>& cost, double limit) {
  const std::size_t rows = cost.size(), cols = cost[0].size();
  std::vector<int> owner(rows, -1);
  for (std::size_t c = 0; c < cols; ++c) {
    std::vector<char> seen(rows, 0);
    std::function<bool(std::size_t)> try_col = [&](std::size_t col) {
      for (std::size_t r = 0; r < rows; ++r) {
        if (!(cost[r][col] <= limit) || seen[r]) continue;
        seen[r] = 1;
        if (owner[r] < 0 || try_col(static_cast<std::size_t>(owner[r]))) {
          owner[r] = static_cast<int>(col);
          return true;
        }
      }
      return false;
    };
    if (!try_col(c)) return false;
  }
  return true;
}

}  // namespace

// Larger instances than brute force can take (up to 120 rows, with forbidden pairs and ties): the
// bottleneck is the smallest cost value at which the plain augmenting-path test finds a perfect
// matching, scanned value by value.
TEST(Assignment, BottleneckMatchesThePlainMatchingOnLargeInstances) {
  Rng rng(12);
  const double inf = std::numeric_limits<double>::infinity();
  for (int trial = 0; trial < 60; ++trial) {
    const std::size_t rows = 2 + rng.below(119);
    const std::size_t cols = 1 + rng.below(rows);
    std::vector<std::vector<double>> cost(rows, std::vector<double>(cols));
    std::vector<double> values;
    for (auto& r : cost)
      for (double& v : r) {
        v = rng.below(10) == 0 ? inf : std::floor(rng.uniform(0, trial % 2 ? 30 : 1000));
        if (std::isfinite(v)) values.push_back(v);
      }
    std::sort(values.begin(), values.end());
    values.erase(std::unique(values.begin(), values.end()), values.end());
    double want = inf;
    for (const double v : values)
      if (kuhn_perfect(cost, v)) {
        want = v;
        break;
      }
    const auto got = bottleneck_assignment(cost);
    ASSERT_EQ(got.feasible, std::isfinite(want)) << "trial " << trial << ", " << rows << " x " << cols;
    if (!got.feasible) continue;
    EXPECT_EQ(got.bottleneck, want) << "trial " << trial << ", " << rows << " x " << cols;
    std::vector<int> used = got.row_of;
    std::sort(used.begin(), used.end());
    EXPECT_EQ(std::adjacent_find(used.begin(), used.end()), used.end()) << "a row used twice";
  }
}

TEST(Assignment, BottleneckMatchesBruteForce) {
  Rng rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t rows = 1 + rng.below(6);
    const std::size_t cols = 1 + rng.below(rows);
    std::vector<std::vector<double>> cost(rows, std::vector<double>(cols));
    for (auto& r : cost)
      for (double& v : r) v = std::floor(rng.uniform(0, 10));  // many ties
    SCOPED_TRACE(fmt::format("trial {}, cost (rows x columns) {}", trial, cost));
    const auto got = bottleneck_assignment(cost);
    const auto want = brute_force(cost);
    ASSERT_TRUE(got.feasible);
    EXPECT_DOUBLE_EQ(got.bottleneck, want.first);
    EXPECT_DOUBLE_EQ(got.total, want.second);
    std::vector<int> used = got.row_of;
    std::sort(used.begin(), used.end());
    EXPECT_EQ(std::adjacent_find(used.begin(), used.end()), used.end()) << "a row used twice";
  }
}

TEST(Assignment, MinSumMatchesBruteForceAndForbiddenPairs) {
  Rng rng(5);
  for (int trial = 0; trial < 100; ++trial) {
    const std::size_t n = 1 + rng.below(6);
    std::vector<std::vector<double>> cost(n, std::vector<double>(n));
    for (auto& r : cost)
      for (double& v : r) v = rng.uniform(0, 10);
    SCOPED_TRACE(fmt::format("trial {}, cost {}", trial, cost));  // shortest round-trip digits
    double best = std::numeric_limits<double>::infinity();
    std::vector<std::size_t> perm(n);
    std::iota(perm.begin(), perm.end(), 0);
    do {
      double s = 0;
      for (std::size_t c = 0; c < n; ++c) s += cost[perm[c]][c];
      best = std::min(best, s);
    } while (std::next_permutation(perm.begin(), perm.end()));
    EXPECT_NEAR(min_sum_assignment(cost).total, best, 1e-9);
  }
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(bottleneck_assignment({{inf, 1.0}, {inf, 2.0}}).feasible);
  const auto forced = bottleneck_assignment({{1.0, inf}, {5.0, 1.0}});
  ASSERT_TRUE(forced.feasible);
  EXPECT_EQ(forced.row_of[0], 0);
  EXPECT_EQ(forced.row_of[1], 1);
}

TEST(Slots, EvenlySpacedAtSeparation) {
  for (int m = 2; m <= 6; ++m) {
    const auto slots = event_slots(Vec3(1, 2, 0), m, 0.5, 0.3);
    ASSERT_EQ(static_cast<int>(slots.size()), m);
    double smallest = std::numeric_limits<double>::infinity();
    for (int i = 0; i < m; ++i) {
      EXPECT_NEAR((slots[i] - Vec3(1, 2, 0)).norm(), slot_radius(m, 0.5), 1e-12);
      for (int j = i + 1; j < m; ++j) smallest = std::min(smallest, (slots[i] - slots[j]).norm());
    }
    // Neighbouring slots are exactly `separation` apart: the circle is the smallest that allows it.
    EXPECT_NEAR(smallest, 0.5, 1e-12);
  }
  EXPECT_EQ(event_slots(Vec3(1, 2, 0), 1, 0.5).front(), Vec3(1, 2, 0));
}

TEST(Slots, TurnAwayFromObstacles) {
  Grid grid(2, {0, 0, 0}, {4, 4, 0}, {40, 40, 1});
  grid.block_box({Vec3(2.05, 0, 0), Vec3(4, 4, 0)});
  EXPECT_FALSE(free_point(grid, event_slots(Vec3(1.8, 2.0, 0), 3, 0.5).front()));  // unturned: one slot blocked
  const auto slots = event_slots(grid, Vec3(1.8, 2.0, 0), 3, 0.5);
  ASSERT_EQ(slots.size(), 3u);
  for (const auto& s : slots) EXPECT_TRUE(free_point(grid, s));
}

TEST(Separation, ResolvedTargetsKeepTheirDistance) {
  Grid grid(2, {0, 0, 0}, {4, 4, 0}, {100, 100, 1});
  std::vector<Vec3> targets(4, Vec3(2, 2, 0));  // coincident (ERRATA note 8)
  targets.push_back(Vec3(2.1, 2.0, 0));
  const std::vector<Vec3> fixed{Vec3(2.3, 2.2, 0)};
  const auto out = resolve_separation(targets, fixed, 0.5, grid);
  EXPECT_GE(smallest_gap(out, fixed), 0.5 - 1e-9);
  for (const auto& p : out) {
    EXPECT_TRUE(std::isfinite(p[0]) && std::isfinite(p[1]));
    EXPECT_TRUE(grid.contains(p));
    EXPECT_LT((p - Vec3(2, 2, 0)).norm(), 1.5);  // moved apart, not scattered
  }
}

TEST(EventHandling, ClosestByPathNotStraightLine) {
  // A wall between the event and the straight-line nearest UAV: the other one reaches it sooner.
  Grid grid(2, {0, 0, 0}, {10, 10, 0}, {50, 50, 1});
  grid.block_box({Vec3(4.9, 0, 0), Vec3(5.1, 9, 0)});
  EventHandling handling(grid, DispatchConfig{});
  ASSERT_FALSE(handling.submit(Event{0, 0.0, Vec3(4, 1, 0), 1}, 2));
  FleetStatus fleet{{Vec3(6, 1, 0), Vec3(1, 6, 0)}, {true, true}, {true, true}};
  const auto out = handling.dispatch(fleet);
  ASSERT_EQ(out.assignments.size(), 1u);
  EXPECT_EQ(out.assignments[0].vehicles, std::vector<int>{1});
}

TEST(EventHandling, RejectsAndQueuesFirstComeFirstServed) {
  Grid grid(2, {0, 0, 0}, {10, 10, 0}, {20, 20, 1});
  grid.block_box({Vec3(0, 0, 0), Vec3(1, 1, 0)});
  for (QueuePolicy policy : {QueuePolicy::hold, QueuePolicy::wait}) {
    EventHandling handling(grid, DispatchConfig{0.5, 1.0, policy});
    EXPECT_TRUE(handling.submit(Event{9, 0.0, Vec3(11, 1, 0), 1}, 3).has_value());   // outside
    EXPECT_TRUE(handling.submit(Event{9, 0.0, Vec3(0.5, 0.5, 0), 1}, 3).has_value());  // blocked
    EXPECT_TRUE(handling.submit(Event{9, 0.0, Vec3(5, 5, 0), 4}, 3).has_value());  // more than the fleet
    ASSERT_FALSE(handling.submit(Event{0, 1.0, Vec3(5, 5, 0), 3}, 3));
    ASSERT_FALSE(handling.submit(Event{1, 2.0, Vec3(8, 8, 0), 1}, 3));
    // Two of three free: the 3-UAV event is first; with hold it takes both, with wait none.
    FleetStatus fleet{{Vec3(2, 2, 0), Vec3(3, 3, 0), Vec3(9, 9, 0)}, {true, true, false}, {true, true, true}};
    const auto out = handling.dispatch(fleet);
    if (policy == QueuePolicy::hold) {
      ASSERT_EQ(out.assignments.size(), 1u);
      EXPECT_EQ(out.assignments[0].event, 0);
      EXPECT_EQ(out.assignments[0].vehicles.size(), 2u);
    } else {
      EXPECT_TRUE(out.assignments.empty());
    }
    EXPECT_EQ(handling.queue(), (std::vector<int>{0, 1}));  // the later event waits behind it
  }
}
