// Event Handling's withdraw (priority by age, docs/liveness.md): an event that gives way to an older one
// releases its slots and vehicles, waits at its place in the queue while the older one is queued or
// dispatched, holds up no event behind it, and is placed again once the older one is over. Checked on the
// queue, the claims and the assignments alone, no simulator.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "core/free_space.hpp"
#include "core/grid.hpp"
#include "core/messages.hpp"
#include "group/dispatch/event_handling.hpp"

using namespace ef;
using namespace ef::dispatch;

namespace {

constexpr double kSeparation = 0.5, kSpacing = 0.53;

int held(const std::vector<int>& holders) {
  return static_cast<int>(std::count_if(holders.begin(), holders.end(), [](int h) { return h >= 0; }));
}

const Assignment* of(const DispatchOutcome& out, int event) {
  for (const auto& a : out.assignments)
    if (a.event == event) return &a;
  return nullptr;
}

}  // namespace

TEST(Withdraw, AnEventThatGivesWayWaitsForTheOlderOneAndHoldsUpNoOne) {
  Grid grid(2, {0, 0, 0}, {10, 10, 0}, {40, 40, 1});
  EventHandling handling(grid, DispatchConfig{kSeparation, 1.0, QueuePolicy::wait, kSpacing}, FreeSpace(grid, {}, 0.05));
  const Event older{0, 0.0, Vec3(3, 3, 0), 2}, younger{1, 1.0, Vec3(4.2, 3, 0), 2}, later{2, 2.0, Vec3(8, 8, 0), 1};
  ASSERT_FALSE(handling.submit(older, 5));
  ASSERT_FALSE(handling.submit(younger, 5));
  FleetStatus fleet;
  fleet.positions = {Vec3(1, 1, 0), Vec3(1, 2, 0), Vec3(6, 1, 0), Vec3(6, 2, 0), Vec3(9, 9, 0)};
  fleet.free.assign(5, true);
  fleet.active.assign(5, true);
  const auto first = handling.dispatch(fleet);
  ASSERT_NE(of(first, 0), nullptr);
  ASSERT_NE(of(first, 1), nullptr);
  for (const auto& a : first.assignments)
    for (const int v : a.vehicles) fleet.free[static_cast<std::size_t>(v)] = false;
  const auto younger_slots = handling.slots(1);
  ASSERT_EQ(younger_slots.size(), 2u);

  // The younger gives way: no slots, no holders, no claims; still queued, ahead of the later event.
  handling.withdraw(1, 0);
  for (const int v : of(first, 1)->vehicles) fleet.free[static_cast<std::size_t>(v)] = true;
  EXPECT_TRUE(handling.slots(1).empty());
  EXPECT_EQ(held(handling.holders(1)), 0);
  for (const Vec3& c : handling.claimed_slots(fleet))
    for (const Vec3& s : younger_slots) EXPECT_GT((c - s).norm(), 0.0);
  auto queue = handling.queue();
  ASSERT_EQ(queue.size(), 1u);
  EXPECT_EQ(queue[0], 1);

  // While the older one is dispatched it takes no UAV, and the later event behind it is served.
  ASSERT_FALSE(handling.submit(later, 5));
  const auto second = handling.dispatch(fleet);
  EXPECT_EQ(of(second, 1), nullptr);
  ASSERT_NE(of(second, 2), nullptr);
  for (const int v : of(second, 2)->vehicles) fleet.free[static_cast<std::size_t>(v)] = false;
  EXPECT_EQ(handling.queue(), std::vector<int>{1});

  // Once the older one is over, it is placed and flown to afresh, clear of what is claimed then.
  handling.complete(0);
  for (const int v : of(first, 0)->vehicles) fleet.free[static_cast<std::size_t>(v)] = true;
  const auto third = handling.dispatch(fleet);
  const Assignment* again = of(third, 1);
  ASSERT_NE(again, nullptr);
  EXPECT_EQ(again->vehicles.size(), 2u);
  EXPECT_EQ(held(handling.holders(1)), 2);
  const auto later_slots = handling.slots(2);
  for (const Vec3& s : again->slots)
    for (const Vec3& c : later_slots) EXPECT_GE((s - c).norm(), kSpacing - 1e-9);
  EXPECT_TRUE(handling.queue().empty());
}

TEST(Withdraw, AnEventThatGivesWayToARejectedOneIsPlacedAtOnce) {
  Grid grid(2, {0, 0, 0}, {10, 10, 0}, {40, 40, 1});
  EventHandling handling(grid, DispatchConfig{kSeparation, 1.0, QueuePolicy::wait, kSpacing}, FreeSpace(grid, {}, 0.05));
  ASSERT_FALSE(handling.submit(Event{0, 0.0, Vec3(3, 3, 0), 1}, 2));
  ASSERT_FALSE(handling.submit(Event{1, 1.0, Vec3(6, 6, 0), 1}, 2));
  FleetStatus fleet;
  fleet.positions = {Vec3(1, 1, 0), Vec3(9, 9, 0)};
  fleet.free.assign(2, true);
  fleet.active.assign(2, true);
  const auto first = handling.dispatch(fleet);
  ASSERT_EQ(first.assignments.size(), 2u);
  handling.withdraw(1, 0);
  handling.complete(0);  // the older one given up: its entry is gone
  fleet.free = {false, true};
  const auto second = handling.dispatch(fleet);
  ASSERT_EQ(second.assignments.size(), 1u);
  EXPECT_EQ(second.assignments[0].event, 1);
  handling.withdraw(7, 0);  // an unknown event: nothing happens
  EXPECT_TRUE(handling.queue().empty());
}
