// Event Handling's ring spacing (DispatchConfig::ring_spacing): a scenario with faults spaces an event's
// ring by the widened safety distance, and falls back to cli.md's ring (slots `separation` apart) where
// the wide one does not fit, so that no event waits on it. Checked with plain distance loops.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/free_space.hpp"
#include "core/grid.hpp"
#include "core/messages.hpp"
#include "group/dispatch/event_handling.hpp"

using namespace ef;
using namespace ef::dispatch;

namespace {

std::vector<Vec3> slots_of(const Grid& grid, const Box* wall, double ring, const Vec3& centre, int uavs) {
  std::vector<Box> boxes;
  if (wall) boxes.push_back(*wall);
  const FreeSpace space(grid, boxes, 0.05);
  EventHandling handling(grid, DispatchConfig{0.5, 1.0, QueuePolicy::wait, ring > 0 ? ring : 0.53, ring},
                         space);
  EXPECT_FALSE(handling.submit(Event{0, 0.0, centre, uavs}, uavs));
  FleetStatus fleet;
  for (int v = 0; v < uavs; ++v) fleet.positions.push_back(Vec3(0.5 + 0.8 * v, 0.5, 0));
  fleet.free.assign(static_cast<std::size_t>(uavs), true);
  fleet.active.assign(static_cast<std::size_t>(uavs), true);
  const auto out = handling.dispatch(fleet);
  if (out.assignments.empty()) return {};
  return out.assignments[0].slots;
}

double closest_pair(const std::vector<Vec3>& slots) {
  double best = 1e9;
  for (std::size_t a = 0; a < slots.size(); ++a)
    for (std::size_t b = a + 1; b < slots.size(); ++b) best = std::min(best, (slots[a] - slots[b]).norm());
  return best;
}

}  // namespace

TEST(RingSpacing, AFaultedScenarioSpacesTheRingByTheSafetyDistance) {
  const Grid grid(2, {0, 0, 0}, {8, 8, 0}, {80, 80, 1});
  for (int uavs : {2, 3, 4}) {
    const auto normative = slots_of(grid, nullptr, 0.0, Vec3(4, 4, 0), uavs);
    const auto wide = slots_of(grid, nullptr, 0.688, Vec3(4, 4, 0), uavs);
    ASSERT_EQ(static_cast<int>(normative.size()), uavs);
    ASSERT_EQ(static_cast<int>(wide.size()), uavs);
    EXPECT_NEAR(closest_pair(normative), 0.5, 1e-9) << uavs;
    EXPECT_NEAR(closest_pair(wide), 0.688, 1e-9) << uavs;
    // Still a ring around the event, each slot within one separation of the normative ring.
    const double r = 0.5 / (2 * std::sin(3.141592653589793 / uavs));
    for (const Vec3& s : wide) {
      EXPECT_NEAR((s - Vec3(4, 4, 0)).norm(), 0.688 / 0.5 * r, 1e-9);
      EXPECT_LT((s - Vec3(4, 4, 0)).norm() - r, 0.5);
    }
  }
}

TEST(RingSpacing, WhereTheWideRingDoesNotFitTheNormativeOneIsPlaced) {
  // A closed room 0.6 m square (0.5 m inside the 0.05 m wall clearance): three slots 0.5 m apart fit in
  // it, three 0.688 m apart do not (three points in a square of side a are at most 1.035 a apart).
  const Grid grid(2, {0, 0, 0}, {8, 8, 0}, {160, 160, 1});
  auto box = [](double x0, double y0, double x1, double y1) {
    Box b;
    b.min = Vec3(x0, y0, 0);
    b.max = Vec3(x1, y1, 0);
    return b;
  };
  const std::vector<Box> boxes{box(0, 0, 3.7, 8), box(4.3, 0, 8, 8), box(3.7, 0, 4.3, 3.7), box(3.7, 4.3, 4.3, 8)};
  Grid room = grid;
  for (const Box& b : boxes) room.block_box(b);
  for (const double ring : {0.0, 0.688}) {
    const FreeSpace space(room, boxes, 0.05);
    EventHandling handling(room, DispatchConfig{0.5, 1.0, QueuePolicy::wait, 0.53, ring}, space);
    EXPECT_FALSE(handling.submit(Event{0, 0.0, Vec3(4, 4, 0), 3}, 3)) << ring;
    FleetStatus fleet;
    for (int v = 0; v < 3; ++v) fleet.positions.push_back(Vec3(3.85 + 0.15 * v, 4.15, 0));
    fleet.free.assign(3, true);
    fleet.active.assign(3, true);
    const auto out = handling.dispatch(fleet);
    ASSERT_EQ(out.assignments.size(), 1u) << ring;
    const auto& slots = out.assignments[0].slots;
    ASSERT_EQ(slots.size(), 3u);
    EXPECT_GE(closest_pair(slots), 0.5 - 1e-9) << ring;
    EXPECT_LT(closest_pair(slots), 0.688) << ring;  // the room holds no wider set
    for (const Vec3& s : slots) EXPECT_TRUE(room.contains(s) && !room.blocked(grid.index((*room.cell_of(s))[0], (*room.cell_of(s))[1]))) << s.transpose();
  }
}
