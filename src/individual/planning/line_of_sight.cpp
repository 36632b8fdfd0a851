// Line of sight between cell centres, traversed exactly in integers (a supercover in the manner of
// Amanatides & Woo, "A fast voxel traversal algorithm", 1987), and the greedy shortcut post-pass.
#include "individual/planning/line_of_sight.hpp"

#include <cassert>
#include <cstdint>
#include <cstdlib>

#include "core/grid_graph.hpp"

namespace ef::planning {

// In cell units the segment runs from a + 1/2 to b + 1/2, so along an axis that moves n cells it
// crosses cell boundaries at t = (2j + 1) / (2n), j = 0 .. n-1. Crossing times of different axes are
// compared by cross-multiplying, with no rounding. Where several axes cross at the same t the segment
// passes through an edge or corner: all cells of that step's bounding box are checked.
bool line_of_sight(const Grid& grid, const Cell& a, const Cell& b) {
  const int dims = grid.dims();
  for (int d = 0; d < 3; ++d) {
    assert(a[d] >= 0 && a[d] < grid.cells()[d]);
    assert(b[d] >= 0 && b[d] < grid.cells()[d]);
  }
  if (grid.blocked(grid.index(a[0], a[1], a[2])) || grid.blocked(grid.index(b[0], b[1], b[2]))) return false;
  std::array<std::int64_t, 3> n{0, 0, 0}, next{0, 0, 0};
  std::array<int, 3> dir{0, 0, 0};
  for (int d = 0; d < dims; ++d) {
    n[d] = std::llabs(static_cast<std::int64_t>(b[d]) - a[d]);
    dir[d] = (b[d] > a[d]) - (b[d] < a[d]);
  }
  Cell c = a;
  while (c != b) {
    // The axes with the earliest next crossing (2 next + 1) / (2 n).
    int best = -1;
    for (int d = 0; d < dims; ++d) {
      if (next[d] >= n[d]) continue;
      if (best < 0 || (2 * next[d] + 1) * n[best] < (2 * next[best] + 1) * n[d]) best = d;
    }
    assert(best >= 0);
    int mask = 0;
    for (int d = 0; d < dims; ++d)
      if (next[d] < n[d] && (2 * next[d] + 1) * n[best] == (2 * next[best] + 1) * n[d]) mask |= 1 << d;
    // The step to the next cell moves along the crossing axes at once: the grid graph's corner rule.
    Cell step{0, 0, 0};
    for (int d = 0; d < dims; ++d)
      if (mask & (1 << d)) step[d] = dir[d];
    if (!step_clear(grid, c, step)) return false;
    for (int d = 0; d < dims; ++d)
      if (mask & (1 << d)) {
        c[d] += dir[d];
        ++next[d];
      }
  }
  return true;
}

std::vector<Cell> shortcut_path(const Grid& grid, const std::vector<Cell>& path) {
  if (path.size() <= 2) return path;
  std::vector<Cell> kept{path.front()};
  std::size_t anchor = 0;
  while (anchor + 1 < path.size()) {
    // Walk forward while the anchor still sees the next path cell; neighbours on a legal grid path
    // always see each other, so this advances at least one cell.
    std::size_t reach = anchor + 1;
    while (reach + 1 < path.size() && line_of_sight(grid, path[anchor], path[reach + 1])) ++reach;
    kept.push_back(path[reach]);
    anchor = reach;
  }
  return kept;
}

double polyline_length(const Grid& grid, const std::vector<Cell>& cells) {
  double length = 0.0;
  for (std::size_t i = 1; i < cells.size(); ++i) length += (grid.centre(cells[i]) - grid.centre(cells[i - 1])).norm();
  return length;
}

std::vector<Vec3> flight_waypoints(const Grid& grid, const std::vector<Cell>& cells, double altitude) {
  std::vector<Vec3> points;
  points.reserve(cells.size());
  for (const Cell& c : cells) {
    Vec3 p = grid.centre(c);
    if (grid.dims() < 3) p[2] = altitude;
    points.push_back(p);
  }
  return points;
}

}  // namespace ef::planning
