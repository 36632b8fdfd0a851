// Planned-path travel distances on the scenario's planning grid (scenario.md, "Path-planning grid"):
// one Dijkstra pass from a source cell gives the grid path length to every cell at once, so the Event
// Handling module ranks the whole fleet by the path each UAV would fly, not by the straight line.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/grid.hpp"
#include "core/grid_graph.hpp"
#include "core/vec.hpp"

namespace ef::planning {

inline constexpr double unreachable = std::numeric_limits<double>::infinity();

// Distances in the grid graph (core/grid_graph.hpp), the planner's graph: GridPlanner::path_length and
// this field agree. The graph is symmetric, so distance(source -> c) is also distance(c -> source).
class TravelField {
 public:
  explicit TravelField(const Grid& grid);

  // Grid path lengths from `source` (a free cell) to every cell; +inf for blocked or unreachable cells.
  // The returned reference stays valid until the next call.
  const std::vector<double>& compute(std::size_t source);
  // The same from the free cell nearest to point p (see nearest_free_cell).
  const std::vector<double>& compute(const Vec3& p);

  // The grid graph's nearest free cell to p clamped into the domain (a non-finite coordinate counts as
  // the domain's lower bound). Returns grid.size() when the grid has no free cell.
  std::size_t nearest_free_cell(const Vec3& p) const;

  const Grid& grid() const { return graph_.grid(); }

 private:
  GridGraph graph_;
  std::vector<double> distance_;
  std::vector<std::uint8_t> settled_;
};

}  // namespace ef::planning
