// The grid graph's moves, corner rule and nearest free cell; see grid_graph.hpp.
#include "core/grid_graph.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace ef {

GridGraph::GridGraph(const Grid& grid) : grid_(grid) {
  const int dims = grid_.dims();
  assert(dims >= 1 && dims <= 3);
  // True step lengths per class, straight = cell size, diagonal = sqrt(dx^2 + dy^2 (+ dz^2)). Unused axes
  // have cell size 0, so a class naming them has the length of its used axes.
  for (int mask = 1; mask < 8; ++mask) {
    double sq = 0.0;
    for (int d = 0; d < 3; ++d)
      if (mask & (1 << d)) sq += grid_.cell_size(d) * grid_.cell_size(d);
    class_length_[static_cast<std::size_t>(mask)] = std::sqrt(sq);
  }
  Cell lo{0, 0, 0}, hi{0, 0, 0};
  for (int d = 0; d < dims; ++d) lo[static_cast<std::size_t>(d)] = -1, hi[static_cast<std::size_t>(d)] = 1;
  for (int dz = lo[2]; dz <= hi[2]; ++dz)
    for (int dy = lo[1]; dy <= hi[1]; ++dy)
      for (int dx = lo[0]; dx <= hi[0]; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        GridMove move;
        move.offset = {dx, dy, dz};
        move.axes = (dx != 0) | ((dy != 0) << 1) | ((dz != 0) << 2);
        move.length = class_length_[static_cast<std::size_t>(move.axes)];
        // Proper, non-empty sub-masks of the moving axes, largest first: each names one corner cell.
        for (int sub = (move.axes - 1) & move.axes; sub > 0; sub = (sub - 1) & move.axes) {
          Cell corner{0, 0, 0};
          for (std::size_t d = 0; d < 3; ++d)
            if (sub & (1 << d)) corner[d] = move.offset[d];
          move.corners[static_cast<std::size_t>(move.corner_count++)] = corner;
        }
        moves_.push_back(move);
      }
}

double GridGraph::step_length(const Cell& a, const Cell& b) const {
  int mask = 0;
  for (std::size_t d = 0; d < 3; ++d) {
    assert(std::abs(a[d] - b[d]) <= 1);
    if (a[d] != b[d]) mask |= 1 << d;
  }
  return class_length_[static_cast<std::size_t>(mask)];
}

bool GridGraph::inside(const Cell& c) const {
  for (std::size_t d = 0; d < 3; ++d)
    if (c[d] < 0 || c[d] >= grid_.cells()[d]) return false;
  return true;
}

bool GridGraph::allowed(const Cell& from, const GridMove& move) const {
  const Cell to{from[0] + move.offset[0], from[1] + move.offset[1], from[2] + move.offset[2]};
  if (!inside(to) || !free(to)) return false;
  for (int k = 0; k < move.corner_count; ++k) {
    const Cell& b = move.corners[static_cast<std::size_t>(k)];
    if (!free({from[0] + b[0], from[1] + b[1], from[2] + b[2]})) return false;
  }
  return true;
}

std::size_t GridGraph::nearest_free_cell(const Vec3& p) const { return ef::nearest_free_cell(grid_, p); }

bool step_clear(const Grid& grid, const Cell& from, const Cell& offset) {
  int mask = 0;
  for (std::size_t d = 0; d < 3; ++d)
    if (offset[d] != 0) mask |= 1 << d;
  // Every cell of the box spanned by `from` and `from + offset` but `from` itself, the target first.
  for (int sub = mask; sub > 0; sub = (sub - 1) & mask) {
    Cell probe = from;
    for (std::size_t d = 0; d < 3; ++d)
      if (sub & (1 << d)) probe[d] += offset[d];
    if (grid.blocked(grid.index(probe[0], probe[1], probe[2]))) return false;
  }
  return true;
}

namespace {

double squared_distance(const Grid& grid, std::size_t cell, const Vec3& p) {
  const Vec3 c = grid.centre(cell);
  double d = 0.0;
  for (int k = 0; k < grid.dims(); ++k) d += (c[k] - p[k]) * (c[k] - p[k]);
  return d;
}

}  // namespace

std::size_t nearest_free_cell(const Grid& grid, const Vec3& p) {
  const int dims = grid.dims();
  for (int d = 0; d < dims; ++d) assert(std::isfinite(p[d]));
  std::size_t best = grid.size();
  double best_d = std::numeric_limits<double>::infinity();
  const auto consider = [&](std::size_t cell) {
    if (grid.blocked(cell)) return;
    const double d = squared_distance(grid, cell, p);
    if (d < best_d || (d == best_d && cell < best)) {
      best_d = d;
      best = cell;
    }
  };
  const auto home = grid.cell_of(p);
  if (!home) {
    for (std::size_t i = 0; i < grid.size(); ++i) consider(i);
    return best;
  }
  const std::size_t own = grid.index((*home)[0], (*home)[1], (*home)[2]);
  if (!grid.blocked(own)) return own;
  double h = grid.cell_size(0);
  int extent = grid.cells()[0];
  for (int d = 1; d < dims; ++d) {
    h = std::min(h, grid.cell_size(d));
    extent = std::max(extent, grid.cells()[static_cast<std::size_t>(d)]);
  }
  // Shells of cells at Chebyshev index distance r from the home cell. p lies within half a cell of the
  // home centre, so every centre of shell r is at least (r - 1/2) h away; stopping once even (r - 1) h
  // exceeds the best distance found leaves half a cell of margin over rounding, so the shells find what
  // a scan of every cell finds, ties included.
  Cell lo{0, 0, 0}, hi{0, 0, 0};
  for (int r = 1; r <= extent; ++r) {
    const double bound = (r - 1) * h;
    if (bound * bound > best_d) break;
    for (std::size_t d = 0; d < static_cast<std::size_t>(dims); ++d) {
      lo[d] = std::max(0, (*home)[d] - r);
      hi[d] = std::min(grid.cells()[d] - 1, (*home)[d] + r);
    }
    for (int z = lo[2]; z <= hi[2]; ++z)
      for (int y = lo[1]; y <= hi[1]; ++y)
        for (int x = lo[0]; x <= hi[0]; ++x) {
          const int ring = std::max({std::abs(x - (*home)[0]), std::abs(y - (*home)[1]), std::abs(z - (*home)[2])});
          if (ring == r) consider(grid.index(x, y, z));
        }
  }
  return best;
}

}  // namespace ef
