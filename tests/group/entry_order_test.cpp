// Entry in order (dispatch/entry_order.hpp), against geometry worked out by hand and against a second flood
// fill written here with plain distance loops (4-neighbour, half the cell, its own grid): a gap between two
// parked slots lets a UAV through exactly when it is two safety distances wide; the pocket of campaign
// seed 59 (long) is filled from its deepest slot; on random slots by walls and boxes every order returned
// is one the second flood fill can walk with the discs a little smaller, and where none is returned, none of
// the m! orders can be walked with the discs a little larger; routes keep the discs and walls; hold-back
// points keep their spacing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <numeric>
#include <vector>

#include "core/free_space.hpp"
#include "core/grid.hpp"
#include "core/rng.hpp"
#include "group/dispatch/entry_order.hpp"

using namespace ef;
using namespace ef::dispatch;

namespace {

constexpr double kSafety = 0.53;

EntryConfig config() {
  EntryConfig c;
  c.safety = kSafety;
  c.reach = 0.1;
  c.cell = 0.025;
  c.spacing = kSafety;
  return c;
}

// The second flood fill: a square of half-size `half` about `centre` at `h` a cell, 4-neighbour, open where
// the space is clear and every parked slot is at least `safety` away; true when an open cell within `reach`
// of slot j joins the square's border.
bool reachable_by_hand(const FreeSpace& space, const Vec3& centre, double half, const std::vector<Vec3>& slots,
                       int j, std::uint32_t parked, double safety, double reach, double h) {
  const int n = 2 * static_cast<int>(std::ceil(half / h)) + 1;
  auto at = [&](int x, int y) {
    return Vec3(centre.x() + (x - n / 2) * h, centre.y() + (y - n / 2) * h, centre.z());
  };
  auto open = [&](int x, int y) {
    const Vec3 p = at(x, y);
    if (!space.clear(p)) return false;
    for (std::size_t k = 0; k < slots.size(); ++k)
      if ((parked >> k & 1u) && std::hypot(p.x() - slots[k].x(), p.y() - slots[k].y()) < safety) return false;
    return true;
  };
  std::vector<char> seen(static_cast<std::size_t>(n) * n, 0);
  std::deque<std::pair<int, int>> queue;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      if ((x == 0 || y == 0 || x == n - 1 || y == n - 1) && open(x, y)) {
        seen[static_cast<std::size_t>(y) * n + x] = 1;
        queue.emplace_back(x, y);
      }
  while (!queue.empty()) {
    const auto [x, y] = queue.front();
    queue.pop_front();
    const Vec3 p = at(x, y);
    if (std::hypot(p.x() - slots[static_cast<std::size_t>(j)].x(), p.y() - slots[static_cast<std::size_t>(j)].y()) <= reach)
      return true;
    const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
    for (int d = 0; d < 4; ++d) {
      const int a = x + dx[d], b = y + dy[d];
      if (a < 0 || b < 0 || a >= n || b >= n || seen[static_cast<std::size_t>(b) * n + a] || !open(a, b)) continue;
      seen[static_cast<std::size_t>(b) * n + a] = 1;
      queue.emplace_back(a, b);
    }
  }
  return false;
}

bool walkable_by_hand(const FreeSpace& space, const Vec3& centre, double half, const std::vector<Vec3>& slots,
                      const std::vector<int>& order, std::size_t from, std::uint32_t parked, double safety) {
  for (std::size_t i = from; i < order.size(); ++i) {
    if (!reachable_by_hand(space, centre, half, slots, order[i], parked, safety, 0.1, 0.0125)) return false;
    parked |= 1u << order[i];
  }
  return true;
}

}  // namespace

TEST(EntryOrder, AGapBetweenTwoParkedSlotsLetsAUavThroughWhenItIsTwoSafetyDistancesWide) {
  // A pocket: the domain's left side at x = 0, boxes above and below the pocket's mouth; the slot to reach
  // lies in it, the two parked slots stand in its mouth, `gap` apart.
  const Grid grid(2, {0, 0, 0}, {8, 8, 0}, {32, 32, 1});
  for (const double gap : {2 * kSafety - 0.06, 2 * kSafety + 0.06}) {
    const double y0 = 4.0;
    const std::vector<Box> boxes = {Box{{0, y0 + 0.8, 0}, {1.2, 8, 0}}, Box{{0, 0, 0}, {1.2, y0 - 0.8, 0}}};
    const FreeSpace space(grid, boxes, 0.05);
    const std::vector<Vec3> slots = {Vec3(0.3, y0, 0), Vec3(1.0, y0 + gap / 2, 0), Vec3(1.0, y0 - gap / 2, 0)};
    ASSERT_TRUE(space.clear(slots[1]) && space.clear(slots[2]));
    const EntryMap map(space, Vec3(0.8, y0, 0), slots, 2.0, config());
    const bool through = map.reachable(0, 0b110);
    EXPECT_EQ(through, gap > 2 * kSafety) << "gap " << gap;
    // With either mouth slot empty the pocket is open.
    EXPECT_TRUE(map.reachable(0, 0b010));
    EXPECT_TRUE(map.reachable(0, 0b100));
    // So the pocket's slot goes first when the mouth is too narrow, and the plan keeps no parked mouth slot
    // that shuts it.
    const auto plan = plan_entry(map, 0b110);
    ASSERT_TRUE(plan.has_value());
    if (!through) {
      EXPECT_EQ(plan->kept, 1u);  // one of the two mouth slots stays, the other clears the way
      EXPECT_EQ(plan->order[1], 0);
    } else {
      EXPECT_EQ(plan->kept, 2u);
      EXPECT_EQ(plan->order.back(), 0);
    }
  }
}

TEST(EntryOrder, ThePocketOfLongSeed59IsFilledFromItsDeepestSlot) {
  // tests/campaign/failures/long-59.yaml: an m = 4 event 0.105 m from the domain's left side; slot 2 lies
  // against the wall between slots 0 and 3, which close it off once parked (0.561 and 0.535 m from it,
  // 0.614 m from each other: narrower than two safety distances).
  const Grid grid(2, {-2.9, 0, 0}, {6.2, 9.1, 0}, {26, 26, 1});
  const FreeSpace space(grid, {}, 0.05);
  const Vec3 centre(-2.795, 7.922, 0);
  const std::vector<Vec3> slots = {Vec3(-2.422, 7.922, 0), Vec3(-2.811, 8.295, 0), Vec3(-2.844, 7.552, 0),
                                   Vec3(-2.367, 7.310, 0)};
  const EntryMap map(space, centre, slots, 2.0, config());
  EXPECT_FALSE(map.reachable(2, 0b1011));
  EXPECT_FALSE(map.reachable(2, 0b1001));
  EXPECT_TRUE(map.reachable(2, 0b0011));
  // What the campaign had parked when it gave the event up: slots 0 and 1. Slot 2 must go in before 3.
  const auto plan = plan_entry(map, 0b0011);
  ASSERT_TRUE(plan.has_value());
  EXPECT_EQ(plan->kept, 2u);
  const auto at = [&](int s) { return std::find(plan->order.begin(), plan->order.end(), s) - plan->order.begin(); };
  EXPECT_LT(at(2), at(3));
  EXPECT_TRUE(walkable_by_hand(space, centre, map.nx() * 0.025 / 2, slots, plan->order, plan->kept, 0b0011, kSafety - 0.03));
  // With all four parked but slot 2, the plan must send one of its two gate keepers out again.
  const auto again = plan_entry(map, 0b1011);
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(again->kept, 2u);
  EXPECT_EQ(again->order[2], 2);
}

TEST(EntryOrder, EveryOrderCanBeWalkedAndNoneIsMissed) {
  Rng rng(20261225);
  int orders = 0, none = 0, reordered = 0;
  for (int trial = 0; trial < 120; ++trial) {
    const Grid grid(2, {0, 0, 0}, {6, 6, 0}, {24, 24, 1});
    std::vector<Box> boxes;
    // Boxes about the domain's corner, m slots about a point in it (each clear, a spacing from the others):
    // pockets, gates and corners.
    const int nb = static_cast<int>(rng.uniform(0, 4));
    for (int b = 0; b < nb; ++b) {
      const double x = rng.uniform(0.0, 2.0), y = rng.uniform(0.0, 2.0);
      boxes.push_back(Box{{x, y, 0}, {x + rng.uniform(0.2, 1.0), y + rng.uniform(0.2, 1.0), 0}});
    }
    const FreeSpace space(grid, boxes, 0.05);
    const int m = 2 + static_cast<int>(rng.uniform(0, 4));
    const Vec3 centre(rng.uniform(0.1, 1.2), rng.uniform(0.1, 1.2), 0);
    std::vector<Vec3> slots;
    for (int tries = 0; tries < 4000 && static_cast<int>(slots.size()) < m; ++tries) {
      const Vec3 p(centre.x() + rng.uniform(-0.8, 0.8), centre.y() + rng.uniform(-0.8, 0.8), 0);
      if (!space.clear(p)) continue;
      bool ok = true;
      for (const Vec3& q : slots) ok = ok && (p - q).norm() >= kSafety;
      if (ok) slots.push_back(p);
    }
    if (static_cast<int>(slots.size()) < m) continue;
    const std::uint32_t parked = static_cast<std::uint32_t>(rng.uniform(0, 1 << m));
    const EntryMap map(space, centre, slots, 2.0, config());
    const double half = map.nx() * 0.025 / 2;
    const auto plan = plan_entry(map, parked);
    if (plan) {
      ++orders;
      ASSERT_EQ(plan->order.size(), slots.size()) << "trial " << trial;
      std::vector<int> sorted = plan->order;
      std::sort(sorted.begin(), sorted.end());
      for (int k = 0; k < m; ++k) ASSERT_EQ(sorted[static_cast<std::size_t>(k)], k) << "trial " << trial;
      std::uint32_t kept = 0;
      for (std::size_t i = 0; i < plan->kept; ++i) kept |= 1u << plan->order[i];
      ASSERT_EQ(kept & ~parked, 0u) << "trial " << trial << ": keeps a slot that was not parked";
      if (plan->kept < static_cast<std::size_t>(std::popcount(parked))) ++reordered;
      EXPECT_TRUE(walkable_by_hand(space, centre, half, slots, plan->order, plan->kept, kept, kSafety - 0.03))
          << "trial " << trial;
      // Routes from outside keep the walls and the parked discs (to a cell and a little).
      std::uint32_t held = kept;
      for (std::size_t i = plan->kept; i < plan->order.size(); ++i) {
        const int j = plan->order[i];
        const Vec3 from(centre.x() + 1.9, centre.y(), 0);
        if (!space.clear(from)) break;
        const auto route = map.route(from, j, held);
        ASSERT_FALSE(route.empty());
        EXPECT_LT((route.back() - slots[static_cast<std::size_t>(j)]).norm(), 1e-12);
        Vec3 a = from;
        for (std::size_t w = 0; w + 1 < route.size(); ++w) {
          const Vec3 b = route[w];
          for (int s = 0; s <= 50; ++s) {
            const Vec3 p = a + (b - a) * (s / 50.0);
            for (int k = 0; k < m; ++k)
              if (held >> k & 1u) {
                EXPECT_GE((p - slots[static_cast<std::size_t>(k)]).norm(), kSafety - 0.04) << "trial " << trial;
              }
          }
          a = b;
        }
        held |= 1u << j;
      }
    } else {
      ++none;
      // No order: then none of the m! orders can be walked even with the discs a little larger, whichever
      // of the parked slots stay.
      std::vector<int> perm(static_cast<std::size_t>(m));
      std::iota(perm.begin(), perm.end(), 0);
      bool any = false;
      do {
        any = any || walkable_by_hand(space, centre, half, slots, perm, 0, 0, kSafety + 0.03);
      } while (!any && std::next_permutation(perm.begin(), perm.end()));
      EXPECT_FALSE(any) << "trial " << trial << ": an order exists";
    }
  }
  std::printf("entry orders: %d found (%d sending parked UAVs out), %d with none\n", orders, reordered, none);
  EXPECT_GT(orders, 20);
  EXPECT_GT(reordered + none, 5);  // the draw reaches the cases that matter
}

TEST(EntryOrder, OtherClaimsCloseTheWayLikeParkedSlots) {
  // A pocket like the gap test's with its mouth 1 m wide and no slot of the event in it: open, until another
  // event's claim stands in the middle of the mouth (0.45 m from either side's clearance: less than a safety
  // distance).
  const Grid grid(2, {0, 0, 0}, {8, 8, 0}, {32, 32, 1});
  const std::vector<Box> boxes = {Box{{0, 4.5, 0}, {1.2, 8, 0}}, Box{{0, 0, 0}, {1.2, 3.5, 0}}};
  const FreeSpace space(grid, boxes, 0.05);
  const std::vector<Vec3> slots = {Vec3(0.3, 4.0, 0), Vec3(2.5, 4.0, 0)};
  EXPECT_TRUE(EntryMap(space, Vec3(1.0, 4.0, 0), slots, 2.0, config()).reachable(0, 0));
  const EntryMap shut(space, Vec3(1.0, 4.0, 0), slots, 2.0, config(), {Vec3(1.2, 4.0, 0)});
  EXPECT_FALSE(shut.reachable(0, 0));
  EXPECT_TRUE(shut.reachable(1, 0b01));
  EXPECT_FALSE(plan_entry(shut, 0).has_value());
}

TEST(EntryOrder, ASlotShutInByWallsHasNoOrder) {
  // The square [0, 0.6]^2 in the domain's corner, closed by two boxes: its slot cannot be reached at all.
  const Grid grid(2, {0, 0, 0}, {6, 6, 0}, {24, 24, 1});
  const FreeSpace space(grid, {Box{{0.6, 0, 0}, {0.8, 0.8, 0}}, Box{{0, 0.6, 0}, {0.8, 0.8, 0}}}, 0.05);
  const std::vector<Vec3> slots = {Vec3(0.3, 0.3, 0), Vec3(1.5, 1.5, 0)};
  const EntryMap map(space, Vec3(0.9, 0.9, 0), slots, 2.0, config());
  EXPECT_FALSE(map.reachable(0, 0));
  EXPECT_TRUE(map.reachable(1, 0b01));
  EXPECT_FALSE(plan_entry(map, 0).has_value());
}

TEST(EntryOrder, HoldBackPointsKeepTheirSpacingTheWallsAndTheClaims) {
  const Grid grid(2, {0, 0, 0}, {6, 6, 0}, {24, 24, 1});
  const FreeSpace space(grid, {Box{{1.0, 1.0, 0}, {2.0, 2.0, 0}}}, 0.05);
  const Vec3 centre(0.4, 0.4, 0);
  const std::vector<Vec3> from = {Vec3(0.3, 0.9, 0), Vec3(0.9, 0.3, 0), Vec3(0.5, 0.5, 0)};
  const std::vector<Vec3> claims = {Vec3(0.2, 1.6, 0), Vec3(2.5, 0.5, 0)};
  const auto holds = hold_back_points(space, centre, 1.5, from, claims, kSafety);
  ASSERT_EQ(holds.size(), from.size());
  for (std::size_t i = 0; i < holds.size(); ++i) {
    EXPECT_TRUE(space.clear(holds[i]));
    EXPECT_GE((holds[i] - centre).norm(), 1.5 - 1e-9);
    for (const Vec3& c : claims) EXPECT_GE((holds[i] - c).norm(), kSafety);
    for (std::size_t k = 0; k < i; ++k) EXPECT_GE((holds[i] - holds[k]).norm(), kSafety);
  }
}
