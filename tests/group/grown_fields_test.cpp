// Event Handling grows each slot's travel field only as far as its assignment needs (event_handling.cpp).
// Checked here against the assignment made from whole fields (TravelField) over every free UAV that can
// reach the event, by the same bottleneck assignment: the same UAVs on the same slots, on random
// obstacle maps, fleets and events, under both queue policies.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/rng.hpp"
#include "group/dispatch/assignment.hpp"
#include "group/dispatch/event_handling.hpp"
#include "individual/planning/travel_field.hpp"

using namespace ef;
using namespace ef::dispatch;

namespace {

Vec3 random_free_point(Rng& rng, const Grid& grid) {
  while (true) {
    const Vec3 p(rng.uniform(0.05, 11.95), rng.uniform(0.05, 7.95), 0);
    const auto c = grid.cell_of(p);
    if (c && !grid.blocked(grid.index((*c)[0], (*c)[1], (*c)[2]))) return p;
  }
}

}  // namespace

TEST(GrownFields, AssignSameAsWholeFields) {
  int events_checked = 0, partial = 0, waited = 0;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    Rng rng(seed);
    Grid grid(2, {0, 0, 0}, {12, 8, 0}, {60, 40, 1});
    const int boxes = static_cast<int>(rng.below(5));
    for (int b = 0; b < boxes; ++b) {
      const double x = rng.uniform(0, 11), y = rng.uniform(0, 7);
      // Some walls span the map, so that some UAVs cannot reach some events at all.
      if (rng.below(3) == 0)
        grid.block_box({Vec3(x, -0.1, 0), Vec3(x + 0.3, 8.1, 0)});
      else
        grid.block_box({Vec3(x, y, 0), Vec3(x + rng.uniform(0.3, 2.5), y + rng.uniform(0.3, 2.5), 0)});
    }
    DispatchConfig config;
    config.queue = seed % 2 ? QueuePolicy::wait : QueuePolicy::hold;
    config.speed = 1.0 + 0.1 * static_cast<double>(seed % 5);
    EventHandling handling(grid, config);
    planning::TravelField whole(grid);
    FleetStatus fleet;
    const int n = 3 + static_cast<int>(rng.below(40));
    for (int v = 0; v < n; ++v) {
      fleet.positions.push_back(random_free_point(rng, grid));
      fleet.free.push_back(true);
      fleet.active.push_back(rng.below(10) != 0);
    }
    for (int e = 0; e < 12; ++e) {
      Event event{e, static_cast<double>(e), random_free_point(rng, grid), 1 + static_cast<int>(rng.below(4))};
      int active = 0;
      for (int v = 0; v < n; ++v) active += fleet.active[v] ? 1 : 0;
      if (handling.submit(event, active)) continue;  // rejected at once (no room, say)
      // What whole fields choose, before the dispatch changes anything.
      std::vector<std::size_t> cell_of(n);
      for (int v = 0; v < n; ++v) cell_of[v] = whole.nearest_free_cell(fleet.positions[v]);
      const auto out = handling.dispatch(fleet);
      const auto slots = handling.slots(e);
      std::vector<std::vector<double>> field;
      for (const Vec3& s : slots) field.push_back(whole.compute(s));
      std::vector<int> usable;
      for (int v = 0; v < n; ++v)
        if (!field.empty() && fleet.free[v] && fleet.active[v] && std::isfinite(field[0][cell_of[v]]))
          usable.push_back(v);
      // The assignment from whole fields (none: the event waits).
      std::vector<std::pair<int, Vec3>> expected;
      if (!slots.empty() && usable.size() >= slots.size()) {
        std::vector<std::vector<double>> cost(usable.size(), std::vector<double>(slots.size()));
        for (std::size_t r = 0; r < usable.size(); ++r)
          for (std::size_t c = 0; c < slots.size(); ++c) cost[r][c] = field[c][cell_of[usable[r]]] / config.speed;
        const auto result = bottleneck_assignment(cost);
        if (result.feasible)
          for (std::size_t c = 0; c < slots.size(); ++c) expected.emplace_back(usable[result.row_of[c]], slots[c]);
      } else if (!slots.empty() && !usable.empty() && config.queue == QueuePolicy::hold) {
        std::vector<std::vector<double>> cost(slots.size(), std::vector<double>(usable.size()));
        for (std::size_t r = 0; r < slots.size(); ++r)
          for (std::size_t c = 0; c < usable.size(); ++c) cost[r][c] = field[r][cell_of[usable[c]]] / config.speed;
        const auto result = bottleneck_assignment(cost);
        if (result.feasible) {
          for (std::size_t c = 0; c < usable.size(); ++c) expected.emplace_back(usable[c], slots[result.row_of[c]]);
          ++partial;
        }
      }
      if (out.assignments.empty()) {
        // Nothing assigned (rejected, not yet placed, or no assignment from whole fields either): dropped,
        // so that each dispatch below assigns only its own event.
        if (out.rejected.empty() && !slots.empty()) {
          EXPECT_TRUE(expected.empty()) << "seed " << seed << " event " << e;
          ++waited;
        }
        handling.complete(e);
        continue;
      }
      ASSERT_EQ(out.assignments.size(), 1u) << "seed " << seed << " event " << e;
      ASSERT_EQ(slots.size(), static_cast<std::size_t>(event.uavs));
      std::sort(expected.begin(), expected.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      const auto& got = out.assignments[0];
      ASSERT_EQ(got.vehicles.size(), expected.size()) << "seed " << seed << " event " << e;
      for (std::size_t k = 0; k < expected.size(); ++k) {
        EXPECT_EQ(got.vehicles[k], expected[k].first) << "seed " << seed << " event " << e;
        EXPECT_EQ(got.slots[k], expected[k].second) << "seed " << seed << " event " << e;
      }
      for (int v : got.vehicles) fleet.free[v] = false;
      ++events_checked;
      const auto queued = handling.queue();
      if (std::find(queued.begin(), queued.end(), e) != queued.end()) {
        handling.complete(e);  // partly held (`hold`): its UAVs stay busy, the event leaves the queue
        continue;
      }
      // Now and then an event ends and its UAVs come free where they stand (at their slots).
      if (rng.below(3) == 0) {
        handling.complete(e);
        for (std::size_t k = 0; k < got.vehicles.size(); ++k) {
          fleet.free[got.vehicles[k]] = true;
          fleet.positions[got.vehicles[k]] = got.slots[k];
        }
      }
    }
  }
  EXPECT_GE(events_checked, 300);
  EXPECT_GE(partial, 10);
  EXPECT_GE(waited, 10);
}
