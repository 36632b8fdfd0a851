// Example 2: path planning on the scenario's grid (paper section III-B): the shortest grid path by A*
// around the obstacles, and its line-of-sight shortcut, the waypoints a UAV flies.
// Usage: 02_plan_a_path [SCENARIO [X0 Y0 X1 Y1]]; by default from the first UAV's start to the far corner.
#include <fmt/format.h>

#include <cstdlib>

#include "scenario/load_scenario.hpp"
#include "individual/planning/grid_planner.hpp"

int main(int argc, char** argv) {
  const ef::Scenario scenario =
      ef::load_scenario(argc > 1 ? argv[1] : EVENTFLEET_SOURCE_DIR "/scenarios/fleet20-obstacles.yaml");
  const ef::Domain& domain = scenario.domain;

  ef::Vec3 from = scenario.vehicles.front().start;
  // The start's mirror image through the domain's centre.
  ef::Vec3 to(domain.lo[0] + domain.hi[0] - from[0], domain.lo[1] + domain.hi[1] - from[1], 0.0);
  if (argc > 5) {
    from = ef::Vec3(std::atof(argv[2]), std::atof(argv[3]), 0.0);
    to = ef::Vec3(std::atof(argv[4]), std::atof(argv[5]), 0.0);
  }

  ef::planning::GridPlanner planner(scenario.grid);
  const ef::planning::PlanResult path = planner.plan(from, to);  // snaps both points to their cells
  if (!path.found) {
    fmt::print("no path from ({}, {}) to ({}, {})\n", from[0], from[1], to[0], to[1]);
    return 1;
  }
  fmt::print("grid path: {} cells, length {:.3f}; shortcut: {} waypoints, length {:.3f}\n", path.cells.size(),
             path.grid_length, path.waypoints.size(), path.shortened_length);
  for (const ef::planning::Cell& cell : path.waypoints) {
    const ef::Vec3 centre = scenario.grid.centre(cell);
    fmt::print("  ({:.3f}, {:.3f})\n", centre[0], centre[1]);
  }
  return 0;
}
