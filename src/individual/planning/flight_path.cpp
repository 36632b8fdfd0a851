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
                                   const Vec3& goal) {
  const Cell a = free_cell_near(grid, to_domain(frame, from));
  const Cell b = free_cell_near(grid, to_domain(frame, goal));
  std::vector<Vec3> out;
  if (line_of_sight(grid, a, b)) {
    out = {from, goal};
  } else {
    PlanOptions options;
    options.shortcut = true;
    const auto result = planner.plan(a, b, nullptr, options);
    if (!result.found) return {};
    out = flight_waypoints(grid, result.waypoints, frame.altitude);
    if (out.empty()) return {};
    out.front() = from;
    out.back() = goal;
  }
  // Consecutive duplicates would make a zero-length segment.
  std::vector<Vec3> clean;
  for (const Vec3& p : out)
    if (clean.empty() || (p - clean.back()).norm() > 1e-9) clean.push_back(p);
  return clean;
}

}  // namespace ef::planning
