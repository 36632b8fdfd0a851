// The flown paths on the grid; see flight_path.hpp.
#include "individual/planning/flight_path.hpp"

#include "core/grid_graph.hpp"
#include "individual/planning/line_of_sight.hpp"

namespace ef::planning {

namespace {

// The free cell nearest to a domain point (the point's own cell when it is free): the grid graph's rule.
Cell free_cell_near(const Grid& grid, const Vec3& p) {
  const std::size_t c = nearest_free_cell(grid, p);
  return grid.coords(c < grid.size() ? c : 0);
}

}  // namespace

std::vector<Vec3> plan_flight_path(const Grid& grid, const FlightFrame& frame, GridPlanner& planner, const Vec3& from,
                                   const Vec3& goal, const FreeSpace* space) {
  const Cell a = free_cell_near(grid, to_domain(frame, from));
  const Cell b = free_cell_near(grid, to_domain(frame, goal));
  const bool walled = space != nullptr && space->bounded();
  const auto clear = [&](const Vec3& p, const Vec3& q) { return !walled || space->segment_clear(p, q); };
  std::vector<Vec3> out;
  if (line_of_sight(grid, a, b) && clear(from, goal)) {
    out = {from, goal};
  } else {
    PlanOptions options;
    options.shortcut = true;
    const auto result = planner.plan(a, b, nullptr, options);
    if (!result.found) return {};
    out = flight_waypoints(grid, result.waypoints, frame.altitude);
    if (out.empty()) return {};
    // The legs as flown, from `from` and to `goal`: where they are clear the shortcut stays (the centres
    // of the end cells, which the shortcut joins, are not flown).
    const auto flown = [&](std::size_t k) { return k == 0 ? from : k + 1 == out.size() ? goal : out[k]; };
    bool kept = true;
    for (std::size_t k = 1; k < out.size() && kept; ++k) kept = clear(flown(k - 1), flown(k));
    if (!kept) {
      // The shortcut passes too near a wall: shortcut the grid path again, each leg as far as it stays
      // clear (the grid path's own steps always do: they keep half a cell from every blocked cell).
      const auto centres = flight_waypoints(grid, result.cells, frame.altitude);
      out = {centres.front()};
      std::size_t i = 0;
      while (i + 1 < centres.size()) {
        std::size_t j = i + 1;
        while (j + 1 < centres.size() && clear(centres[i], centres[j + 1])) ++j;
        out.push_back(centres[j]);
        i = j;
      }
    }
    // One cell (from and goal in it, the direct leg not clear): its centre stands for both ends.
    if (out.size() == 1) out.push_back(out.front());
    const Vec3 first = out.front(), last = out.back();
    out.front() = from;
    out.back() = goal;
    // The legs from the vehicle and to the goal: through the cell centres where the direct leg is not clear.
    if (out.size() >= 2 && !clear(out[0], out[1]) && (first - from).norm() > 1e-9) out.insert(out.begin() + 1, first);
    if (out.size() >= 2 && !clear(out[out.size() - 2], out.back()) && (last - goal).norm() > 1e-9)
      out.insert(out.end() - 1, last);
  }
  // Consecutive duplicates would make a zero-length segment.
  std::vector<Vec3> clean;
  for (const Vec3& p : out)
    if (clean.empty() || (p - clean.back()).norm() > 1e-9) clean.push_back(p);
  return clean;
}

}  // namespace ef::planning
