// The coarse re-coverage problem; see coarsen.hpp.
#include "group/coverage/coarsen.hpp"

#include <algorithm>
#include <array>

namespace ef::coverage {

CoverageProblem coarsen(const CoverageProblem& fine, int max_cells) {
  const Grid& g = fine.grid;
  std::array<int, 3> factor{1, 1, 1}, cells = g.cells();
  bool changed = false;
  for (int d = 0; d < g.dims(); ++d) {
    const auto k = static_cast<std::size_t>(d);
    factor[k] = std::max(1, (g.cells()[k] + max_cells - 1) / max_cells);
    while (g.cells()[k] % factor[k] != 0) ++factor[k];
    cells[k] = g.cells()[k] / factor[k];
    changed = changed || factor[k] > 1;
  }
  // A wall thinner than a coarse cell would vanish from the geodesic distance: keep the scenario's grid.
  if (!changed || fine.distance == DistanceKind::geodesic) return fine;
  CoverageProblem out;
  out.grid = Grid(g.dims(), g.lo(), g.hi(), cells);
  out.cost = fine.cost;
  out.speeds = fine.speeds;
  out.density.assign(fine.density.size(), std::vector<double>(out.grid.size(), 0.0));
  std::vector<int> free_cells(out.grid.size(), 0);
  for (std::size_t c = 0; c < g.size(); ++c) {
    const auto f = g.coords(c);
    const std::size_t cc = out.grid.index(f[0] / factor[0], f[1] / factor[1], f[2] / factor[2]);
    if (!g.blocked(c)) ++free_cells[cc];
    for (std::size_t m = 0; m < fine.density.size(); ++m) out.density[m][cc] += fine.density[m][c];
  }
  for (std::size_t cc = 0; cc < out.grid.size(); ++cc)
    if (free_cells[cc] == 0) out.grid.set_blocked(cc, true);
  return out;
}

}  // namespace ef::coverage
