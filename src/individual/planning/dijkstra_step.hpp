// The step that TravelField (a whole field at once) and FieldSearch (a field grown as far as it is
// needed) share, so that both settle the same cells in the same order with the same relaxations: the
// open list, ordered by distance with ties by cell index, and the settling of one cell.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <queue>
#include <utility>
#include <vector>

#include "core/grid_graph.hpp"

namespace ef::planning {

using OpenEntry = std::pair<double, std::size_t>;  // (distance, cell): ties settle by cell index
using OpenList = std::priority_queue<OpenEntry, std::vector<OpenEntry>, std::greater<>>;

// Settles `cell` at `dist` and relaxes its moves: each neighbour not yet settled that is nearer through
// `cell` than it was takes that distance and enters the open list.
inline void settle_cell(const GridGraph& graph, std::size_t cell, double dist, std::vector<double>& distance,
                        std::vector<std::uint8_t>& settled, OpenList& open) {
  const Grid& grid = graph.grid();
  settled[cell] = 1;
  const Cell c = grid.coords(cell);
  for (const GridMove& move : graph.moves()) {
    if (!graph.allowed(c, move)) continue;
    const std::size_t to = grid.index(c[0] + move.offset[0], c[1] + move.offset[1], c[2] + move.offset[2]);
    if (settled[to]) continue;
    const double d = dist + move.length;
    if (d < distance[to]) {
      distance[to] = d;
      open.emplace(d, to);
    }
  }
}

}  // namespace ef::planning
