// The coarse re-coverage problem; see coarsen.hpp.
#include "group/coverage/coarsen.hpp"

#include <algorithm>
#include <array>
#include <vector>

#include "core/grid_graph.hpp"

namespace ef::coverage {

CoverageProblem coarsen(const CoverageProblem& fine, int max_cells) {
  const Grid& g = fine.grid;
  std::array<int, 3> factor{1, 1, 1}, cells = g.cells();
  bool changed = false;
  for (int d = 0; d < g.dims(); ++d) {
    const auto k = static_cast<std::size_t>(d);
    factor[k] = std::max(1, (g.cells()[k] + max_cells - 1) / max_cells);
    while (g.cells()[k] % factor[k] != 0) ++factor[k];
    // Geodesic: at most a factor 2, where it divides (a coarser cell closes corridors a few cells wide).
    if (fine.distance == DistanceKind::geodesic) factor[k] = factor[k] > 1 && g.cells()[k] % 2 == 0 ? 2 : 1;
    cells[k] = g.cells()[k] / factor[k];
    changed = changed || factor[k] > 1;
  }
  if (!changed) return fine;
  CoverageProblem out;
  out.grid = Grid(g.dims(), g.lo(), g.hi(), cells);
  out.cost = fine.cost;
  out.distance = fine.distance;
  out.speeds = fine.speeds;
  out.density.assign(fine.density.size(), std::vector<double>(out.grid.size(), 0.0));
  std::vector<int> free_cells(out.grid.size(), 0);
  for (std::size_t c = 0; c < g.size(); ++c) {
    const auto f = g.coords(c);
    const std::size_t cc = out.grid.index(f[0] / factor[0], f[1] / factor[1], f[2] / factor[2]);
    if (!g.blocked(c)) ++free_cells[cc];
    for (std::size_t m = 0; m < fine.density.size(); ++m) out.density[m][cc] += fine.density[m][c];
  }
  // Euclidean: blocked where every fine cell is. Geodesic: blocked where any fine cell is, so that no
  // wall thinner than a coarse cell opens a way through; the demand of the free fine cells in such a
  // coarse cell moves to the nearest free coarse cell.
  const bool walls = fine.distance == DistanceKind::geodesic;
  std::vector<std::size_t> moved;
  for (std::size_t cc = 0; cc < out.grid.size(); ++cc) {
    const std::size_t fine_cells = static_cast<std::size_t>(factor[0]) * static_cast<std::size_t>(factor[1]) * static_cast<std::size_t>(factor[2]);
    const bool blocked = walls ? free_cells[cc] < static_cast<int>(fine_cells) : free_cells[cc] == 0;
    if (!blocked) continue;
    out.grid.set_blocked(cc, true);
    if (free_cells[cc] > 0) moved.push_back(cc);
  }
  for (std::size_t cc : moved) {
    const std::size_t to = nearest_free_cell(out.grid, out.grid.centre(cc));
    for (auto& level : out.density) {
      if (to < out.grid.size()) level[to] += level[cc];
      level[cc] = 0.0;
    }
  }
  return out;
}

}  // namespace ef::coverage
