// Connected parts of the grid graph by breadth-first search; see grid_components.hpp.
#include "individual/planning/grid_components.hpp"

namespace ef::planning {

GridComponents::GridComponents(const GridGraph& graph) {
  const Grid& grid = graph.grid();
  label_.assign(grid.size(), kNone);
  std::vector<std::size_t> queue;
  for (std::size_t start = 0; start < grid.size(); ++start) {
    if (grid.blocked(start) || label_[start] != kNone) continue;
    const std::uint32_t id = count_++;
    label_[start] = id;
    queue.assign(1, start);
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const Cell c = grid.coords(queue[head]);
      for (const GridMove& move : graph.moves()) {
        if (!graph.allowed(c, move)) continue;
        const std::size_t t = grid.index(c[0] + move.offset[0], c[1] + move.offset[1], c[2] + move.offset[2]);
        if (label_[t] != kNone) continue;
        label_[t] = id;
        queue.push_back(t);
      }
    }
  }
}

}  // namespace ef::planning
