// The slot manager (cli.md, "Slots when events crowd each other") against the rule itself, checked
// here by plain distance loops: every slot free, the slots a separation apart from each other and from
// every claim, each within one separation of the event's ring.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/grid.hpp"
#include "core/rng.hpp"
#include "group/dispatch/slot_manager.hpp"
#include "group/dispatch/slots.hpp"

using namespace ef;
using namespace ef::dispatch;

namespace {

constexpr double kSeparation = 0.5;

Grid open_grid() { return Grid(2, {0, 0, 0}, {10, 10, 0}, {40, 40, 1}); }

// The rule, written out independently of slot_manager.cpp. Returns "" or what is broken.
std::string breaks_rule(const Grid& grid, const Vec3& centre, int uavs, const std::vector<Vec3>& slots,
                        const std::vector<Vec3>& claimed) {
  if (static_cast<int>(slots.size()) != uavs) return "wrong number of slots";
  const double r = uavs <= 1 ? 0.0 : kSeparation / (2.0 * std::sin(std::numbers::pi / uavs));
  for (std::size_t i = 0; i < slots.size(); ++i) {
    const Vec3& p = slots[i];
    if (!grid.contains(p)) return "slot outside the domain";
    const auto c = grid.cell_of(p);
    if (!c || grid.blocked(grid.index((*c)[0], (*c)[1], (*c)[2]))) return "slot in a blocked cell";
    const double off_ring = std::abs((p - centre).norm() - r);
    if (off_ring > kSeparation + 1e-9) return "slot more than one separation off the ring";
    for (const Vec3& q : claimed)
      if ((p - q).norm() < kSeparation - 1e-9) return "slot too close to a claim";
    for (std::size_t j = i + 1; j < slots.size(); ++j)
      if ((p - slots[j]).norm() < kSeparation - 1e-9) return "two slots too close";
  }
  return "";
}

}  // namespace

TEST(SlotManager, WithoutClaimsTheRingIsThePlainRing) {
  const Grid grid = open_grid();
  for (int m = 1; m <= 6; ++m) {
    const Vec3 centre(5, 5, 0);
    const auto got = place_slots(grid, centre, m, kSeparation, {});
    const auto ring = event_slots(grid, centre, m, kSeparation);
    ASSERT_EQ(got.size(), ring.size()) << "m = " << m;
    for (std::size_t k = 0; k < got.size(); ++k) EXPECT_EQ(got[k], ring[k]) << "m = " << m << " slot " << k;
  }
}

TEST(SlotManager, TheSamePointTwiceAndCloseNeighboursArePlacedApart) {
  const Grid grid = open_grid();
  for (int m = 1; m <= 4; ++m) {
    const Vec3 a(5, 5, 0);
    const auto first = place_slots(grid, a, m, kSeparation, {});
    ASSERT_EQ(first.size(), static_cast<std::size_t>(m));
    for (const Vec3& b : {a, Vec3(5.46, 5, 0), Vec3(5.2, 5.1, 0)}) {
      const auto second = place_slots(grid, b, m, kSeparation, first);
      ASSERT_FALSE(second.empty()) << "m = " << m << ", second event at " << b.transpose();
      EXPECT_EQ(breaks_rule(grid, b, m, second, first), "") << "m = " << m;
    }
  }
}

TEST(SlotManager, CornersWallsAndObstaclesKeepTheRule) {
  Grid grid = open_grid();
  // A pillar of 4 cells in the middle.
  for (int i = 19; i <= 20; ++i)
    for (int j = 19; j <= 20; ++j) grid.set_blocked(grid.index(i, j, 0), true);
  for (const Vec3& c : {Vec3(0.05, 0.05, 0), Vec3(9.95, 5, 0), Vec3(4.7, 4.9, 0), Vec3(5.3, 5.3, 0)})
    for (int m = 1; m <= 4; ++m) {
      const auto slots = place_slots(grid, c, m, kSeparation, {});
      ASSERT_FALSE(slots.empty()) << "m = " << m << " at " << c.transpose();
      EXPECT_EQ(breaks_rule(grid, c, m, slots, {}), "") << "m = " << m << " at " << c.transpose();
    }
}

TEST(SlotManager, NoRoomMeansWaitingNotABrokenRule) {
  const Grid grid = open_grid();
  // Claims on a tight lattice around the event: nothing within reach keeps a separation from them.
  std::vector<Vec3> claimed;
  for (int i = -6; i <= 6; ++i)
    for (int j = -6; j <= 6; ++j) claimed.push_back(Vec3(5 + 0.3 * i, 5 + 0.3 * j, 0));
  EXPECT_TRUE(place_slots(grid, Vec3(5, 5, 0), 2, kSeparation, claimed).empty());
  // Remove the claims on one side: now there is room, and the result keeps the rule.
  std::erase_if(claimed, [](const Vec3& q) { return q.x() > 5.0; });
  const auto slots = place_slots(grid, Vec3(5, 5, 0), 2, kSeparation, claimed);
  ASSERT_FALSE(slots.empty());
  EXPECT_EQ(breaks_rule(grid, Vec3(5, 5, 0), 2, slots, claimed), "");
}

TEST(SlotManager, RandomCrowdsNeverBreakTheRule) {
  Grid grid = open_grid();
  for (int i = 8; i < 12; ++i) grid.set_blocked(grid.index(i, 30, 0), true);
  int placed = 0, waiting = 0;
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    Rng rng(seed);
    // Events one after another in a small area, each placed against the ones before.
    std::vector<Vec3> claimed;
    const Vec3 hub(rng.uniform(0.2, 9.8), rng.uniform(0.2, 9.8), 0);
    for (int e = 0; e < 4; ++e) {
      const int m = 1 + static_cast<int>(rng.below(4));
      Vec3 c = hub + Vec3(rng.uniform(-0.4, 0.4), rng.uniform(-0.4, 0.4), 0);
      c.x() = std::clamp(c.x(), 0.01, 9.99);
      c.y() = std::clamp(c.y(), 0.01, 9.99);
      const auto slots = place_slots(grid, c, m, kSeparation, claimed);
      if (slots.empty()) {
        ++waiting;
        continue;
      }
      ++placed;
      ASSERT_EQ(breaks_rule(grid, c, m, slots, claimed), "") << "seed " << seed << ", event " << e;
      claimed.insert(claimed.end(), slots.begin(), slots.end());
    }
  }
  EXPECT_GT(placed, 900) << "most crowded events find room";
  EXPECT_GT(waiting, 0) << "the campaign must reach crowds with no room";
}
