// The flown paths on the grid; see flight_path.hpp.
#include "individual/planning/flight_path.hpp"

#include "individual/planning/line_of_sight.hpp"

namespace ef::planning {

namespace {

// The free cell nearest to a domain point (the point's own cell when it is free).
Cell free_cell_near(const Grid& grid, const Vec3& p) {
  if (auto c = grid.cell_of(p); c && !grid.blocked(grid.index((*c)[0], (*c)[1], (*c)[2]))) return *c;
  std::size_t best = 0;
  double best_d = -1.0;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    if (grid.blocked(i)) continue;
    const double d = (grid.centre(i) - p).squaredNorm();
    if (best_d < 0.0 || d < best_d) {
      best_d = d;
      best = i;
    }
  }
  return grid.coords(best);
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
