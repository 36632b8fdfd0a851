// The planning grid as a graph (scenario.md, "Path-planning grid"): its moves, their lengths, the corner
// rule and the nearest free cell, the one definition the planner, the travel fields, line of sight and
// the coverage projection share.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "core/grid.hpp"
#include "core/vec.hpp"

namespace ef {

// A grid cell (i, j, k); unused dimensions are 0.
using Cell = std::array<int, 3>;

// One move of the graph: an offset in {-1, 0, 1}^dims but zero.
struct GridMove {
  Cell offset{0, 0, 0};
  int axes = 0;         // the step class: bit d set when the move changes coordinate d
  double length = 0.0;  // straight line between the cell centres: sqrt of the moving axes' squared cell sizes
  // The cells of the move's bounding box besides its source and target (offsets from the source), which
  // the corner rule needs free: the two beside a 2-D diagonal, the six others of a 3-D body diagonal's
  // 2x2x2 box. Ordered by descending sub-mask of `axes`, the order the planner checks them in.
  int corner_count = 0;
  std::array<Cell, 6> corners{};
};

// The movement model: 8-connected in 2-D, 26 in 3-D, 2 in 1-D; each step as long as the straight line
// between the cell centres; no corner cutting (a step needs every cell of its bounding box free). The
// graph is symmetric: a move is allowed from a to b exactly when its reverse is allowed from b to a.
class GridGraph {
 public:
  GridGraph() = default;
  explicit GridGraph(const Grid& grid);

  const Grid& grid() const { return grid_; }
  int dims() const { return grid_.dims(); }
  // Every move, x fastest then y then z, each component from -1 to 1.
  const std::vector<GridMove>& moves() const { return moves_; }
  // Length of a step of class `axes` (bit d: moves along axis d); 0 for axes = 0.
  double step_length(int axes) const { return class_length_[static_cast<std::size_t>(axes)]; }
  // Length of the step between neighbouring cells a and b.
  double step_length(const Cell& a, const Cell& b) const;

  bool inside(const Cell& c) const;
  bool free(const Cell& c) const { return !grid_.blocked(grid_.index(c[0], c[1], c[2])); }
  // The corner rule: the move from free cell `from` stays in the grid and its target and corners are free.
  bool allowed(const Cell& from, const GridMove& move) const;

  // See ef::nearest_free_cell below.
  std::size_t nearest_free_cell(const Vec3& p) const;

 private:
  Grid grid_;
  std::vector<GridMove> moves_;
  std::array<double, 8> class_length_{};
};

// The corner rule for any unit offset (components in {-1, 0, 1}) from cell `from`, whose target lies in
// the grid: the target and every other cell of the step's bounding box are free.
bool step_clear(const Grid& grid, const Cell& from, const Cell& offset);

// The free cell nearest to point p (finite coordinates): p's own cell when it is free; otherwise the
// free cell whose centre is nearest to p (squared distance summed over the used dimensions), ties by
// the lowest index. Returns grid.size() when the grid has no free cell. A point in the domain is found by
// growing shells of cells around its own, so the cost follows how deep p lies in an obstacle; a point
// outside the domain scans every cell (callers that want the domain's nearest point clamp p first).
std::size_t nearest_free_cell(const Grid& grid, const Vec3& p);

}  // namespace ef
