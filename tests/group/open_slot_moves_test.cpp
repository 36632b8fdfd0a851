// Event Handling with a FreeSpace: when a UAV on its way to a slot fails (it lands where it is) and its
// slot opens again, a slot that the landed UAV now sits on, within the slot spacing, moves before another
// UAV is sent: to a clear point the spacing from every claim. Checked with plain distance loops and brute
// force (tests/core/brute_walls.hpp) on random events near walls.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "../core/brute_walls.hpp"
#include "core/free_space.hpp"
#include "core/grid.hpp"
#include "core/messages.hpp"
#include "core/rng.hpp"
#include "group/dispatch/event_handling.hpp"

using namespace ef;
using namespace ef::dispatch;
using testing_walls::BruteWalls;

namespace {

constexpr double kSeparation = 0.5, kSpacing = 0.53, kClearance = 0.05;

}  // namespace

TEST(OpenSlot, ASlotALandedUavSitsOnMovesBeforeTheNextUavIsSent) {
  int moved = 0, stayed = 0, waited = 0;
  for (std::uint64_t seed = 1; seed <= 150; ++seed) {
    Rng rng(seed);
    Grid grid(2, {0, 0, 0}, {8, 6, 0}, {16, 12, 1});
    for (std::size_t c = 0; c < grid.size(); ++c) grid.set_blocked(c, rng.uniform() < 0.08);
    Box box;
    box.min = Vec3(rng.uniform(1, 6), rng.uniform(1, 4), 0);
    box.max = box.min + Vec3(rng.uniform(0.3, 1.2), rng.uniform(0.3, 1.2), 0);
    grid.block_box(box);
    const std::vector<Box> boxes{box};
    const BruteWalls brute(grid, boxes);
    const FreeSpace space(grid, boxes, kClearance);
    EventHandling handling(grid, DispatchConfig{kSeparation, 1.0, QueuePolicy::wait, kSpacing}, space);

    // An event near the walls, served by `uavs` UAVs; one spare far away.
    Vec3 centre;
    do {
      centre = Vec3(rng.uniform(0, 8), rng.uniform(0, 6), 0);
    } while (!brute.clear(centre, kClearance) || brute.distance(centre) > 0.8);
    const int uavs = 2 + static_cast<int>(rng.below(3));
    if (handling.submit(Event{0, 0.0, centre, uavs}, uavs + 1)) continue;  // no room at all: rejected
    FleetStatus fleet;
    for (int v = 0; v <= uavs; ++v) {
      Vec3 p;
      do {
        p = Vec3(rng.uniform(0, 8), rng.uniform(0, 6), 0);
      } while (!brute.clear(p, kClearance) || (p - centre).norm() < 2.0);
      fleet.positions.push_back(p);
    }
    fleet.free.assign(static_cast<std::size_t>(uavs) + 1, true);
    fleet.active.assign(static_cast<std::size_t>(uavs) + 1, true);
    fleet.free.back() = false;  // the spare is busy for the first dispatch
    const auto first = handling.dispatch(fleet);
    if (first.assignments.empty()) continue;  // no slots yet
    ASSERT_EQ(first.assignments.size(), 1u) << "seed " << seed;
    const Assignment& a = first.assignments[0];
    ASSERT_EQ(static_cast<int>(a.vehicles.size()), uavs) << "seed " << seed;

    // Its first UAV fails on the way, landing near its slot (on it, or up to 0.8 m off).
    const int failed = a.vehicles[0];
    const Vec3 slot = a.slots[0];
    Vec3 landed = slot;
    if (rng.uniform() < 0.7) {
      const double angle = rng.uniform(0, 6.283185307179586), off = rng.uniform(0, 0.8);
      landed += off * Vec3(std::cos(angle), std::sin(angle), 0);
    }
    for (const int v : a.vehicles) fleet.free[static_cast<std::size_t>(v)] = false;
    fleet.active[static_cast<std::size_t>(failed)] = false;
    fleet.positions[static_cast<std::size_t>(failed)] = landed;
    fleet.free.back() = true;  // the spare is free now
    handling.reopen(0, failed);
    const auto second = handling.dispatch(fleet);
    const std::string where = "seed " + std::to_string(seed) + ": slot " + "(" + std::to_string(slot.x()) + ", " +
                              std::to_string(slot.y()) + "), landed " + std::to_string((landed - slot).norm()) +
                              " m off";
    if (second.assignments.empty()) {
      // No point keeps the spacing yet: the event waits, and its slot is where it was.
      ++waited;
      EXPECT_LT((landed - slot).norm(), kSpacing) << where;
      continue;
    }
    ASSERT_EQ(second.assignments.size(), 1u) << where;
    const Assignment& b = second.assignments[0];
    ASSERT_EQ(b.vehicles, std::vector<int>{uavs}) << where;  // the spare
    const Vec3 now = b.slots[0];
    // The slot the spare flies to: clear and the spacing from the landed UAV.
    EXPECT_TRUE(brute.clear(now, kClearance)) << where;
    EXPECT_GE((now - landed).norm(), kSpacing - 1e-9) << where << ", now " << (now - landed).norm() << " from it";
    if ((landed - slot).norm() >= kSpacing) {
      // A slot the landed UAV does not sit on stays (the ring keeps its own chord).
      EXPECT_EQ(now, slot) << where;
      ++stayed;
    } else {
      // Moved: placed on its own, the spacing from the event's other slots too.
      EXPECT_NE(now, slot) << where;
      for (std::size_t s = 1; s < a.slots.size(); ++s)
        EXPECT_GE((now - a.slots[s]).norm(), kSpacing - 1e-9) << where << ", slot " << s;
      ++moved;
    }
  }
  EXPECT_GT(moved, 50);
  EXPECT_GT(stayed, 10);
  std::printf("[ open slot ] %d moved off a landed UAV, %d stayed (the UAV landed beyond the spacing), %d waiting\n",
              moved, stayed, waited);
}

// A faulted scenario's wider ring (ring and slot spacing 0.69 m, the avoidance's widened safety distance):
// an m = 3 event whose first UAV lands exactly on its slot. The open slot must move within one separation
// of that ring; the normative ring's narrower band holds no point 0.69 m from the landed UAV and both other
// slots, and the event waited for ever there (a 100-UAV soak never ended). With UAVs out of service all
// round it, no point can ever keep the spacing: the event is rejected instead of waiting for ever.
TEST(OpenSlot, TheWiderRingOfAFaultedScenarioFindsRoomOrTheEventIsRejected) {
  constexpr double kWide = 0.69;
  const Grid grid(2, {0, 0, 0}, {10, 10, 0}, {40, 40, 1});
  const FreeSpace space(grid, {}, kClearance);
  const Vec3 centre(5.0, 5.0, 0.0);
  for (const bool surrounded : {false, true}) {
    DispatchConfig config{kSeparation, 1.0, QueuePolicy::wait, kWide};
    config.ring_spacing = kWide;
    EventHandling handling(grid, config, space);
    ASSERT_FALSE(handling.submit(Event{0, 0.0, centre, 3}, 4));
    FleetStatus fleet;
    for (int v = 0; v < 4; ++v) fleet.positions.push_back(Vec3(1.0 + 2.0 * v, 1.0, 0.0));
    fleet.free = {true, true, true, false};
    fleet.active = {true, true, true, true};
    const auto first = handling.dispatch(fleet);
    ASSERT_EQ(first.assignments.size(), 1u);
    const Assignment& a = first.assignments[0];
    const double ring = a.slots.empty() ? 0.0 : (a.slots[0] - centre).norm();
    EXPECT_NEAR(ring, kWide / std::sqrt(3.0), 1e-9);  // the wider ring
    const int failed = a.vehicles[0];
    for (const int v : a.vehicles) fleet.free[static_cast<std::size_t>(v)] = false;
    fleet.active[static_cast<std::size_t>(failed)] = false;
    fleet.positions[static_cast<std::size_t>(failed)] = a.slots[0];  // landed on its slot
    if (surrounded)
      for (int k = 0; k < 16; ++k) {  // landed UAVs all round, 0.75 m out
        const double angle = 6.283185307179586 * k / 16.0;
        fleet.positions.push_back(centre + 0.75 * Vec3(std::cos(angle), std::sin(angle), 0.0));
        fleet.free.push_back(false);
        fleet.active.push_back(false);
      }
    fleet.free[3] = true;  // the spare
    handling.reopen(0, failed);
    const auto second = handling.dispatch(fleet);
    if (surrounded) {
      EXPECT_TRUE(second.assignments.empty());
      ASSERT_EQ(second.rejected.size(), 1u) << "an event no point will ever fit must not wait for ever";
      EXPECT_EQ(second.rejected[0].first, 0);
      continue;
    }
    ASSERT_EQ(second.assignments.size(), 1u) << "the open slot found no room";
    const Assignment& b = second.assignments[0];
    ASSERT_EQ(b.vehicles, std::vector<int>{3});
    const Vec3 now = b.slots[0];
    EXPECT_GE((now - a.slots[0]).norm(), kWide - 1e-9);  // from the landed UAV
    for (std::size_t s = 1; s < a.slots.size(); ++s) EXPECT_GE((now - a.slots[s]).norm(), kWide - 1e-9);
    EXPECT_LE((now - centre).norm(), ring + kSeparation + 1e-9);  // within one separation of the ring
  }
}
