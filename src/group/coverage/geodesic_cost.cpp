// The geodesic coverage cost (detail/geodesic_cost.hpp). Eq. (5) with the distance's gradient: for a
// cell c owned at level m by UAV i, d d_i(c) / d p_i = (p_i - q) / |p_i - q|, q the first point after
// p_i on the shortest path (the cell centre when p_i sees it, else the first obstacle corner it bends
// at). So dJ/dp_i = sum phi f_i'(d) (p_i - q)/|p_i - q|, which is the paper's 2 phi (p_i - c) where
// nothing is in the way. Step scales as in the Euclidean kernel: 2 sum phi for squared (the step goes
// to the centroid of the points p_i - d u, the cells unfolded onto the first legs), the Weiszfeld scale
// sum phi / (v max(d, cell / 2)) for travel_time.
#include "group/coverage/detail/geodesic_cost.hpp"

#include <algorithm>
#include <cmath>

#include "group/coverage/detail/check_positions.hpp"
#include "group/coverage/detail/neumaier.hpp"
#include "group/coverage/geodesic_field.hpp"

namespace ef::coverage::detail {

CoverageEvaluation evaluate_geodesic(const CoverageProblem& problem, const std::vector<Vec3>& positions,
                                     ResponsibilityRegions* regions, GeodesicWorkspace& workspace) {
  check_positions(problem, positions);
  const Grid& grid = problem.grid;
  const std::size_t n = positions.size();
  const int M = problem.levels();
  std::vector<Vec3> p(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = project_to_free_space(grid, positions[i]);
  const GeodesicLabels& labels = workspace.nearest(grid, p, M);
  const double half_cell = 0.5 * std::min(grid.cell_size(0), grid.cell_size(1));
  const bool squared = problem.cost == CostKind::squared;

  CoverageEvaluation ev;
  ev.gradient.assign(n, Vec3::Zero());
  ev.mass.assign(n, 0.0);
  ev.step_scale.assign(n, 0.0);
  Neumaier cost;
  for (std::size_t c = 0; c < grid.size(); ++c) {
    const auto cell = labels.at(c);
    for (int m = 0; m < M; ++m) {
      const GeodesicLabel& label = cell[static_cast<std::size_t>(m)];
      if (regions) regions->owner[static_cast<std::size_t>(m)][c] = label.source;
      const double w = problem.density[static_cast<std::size_t>(m)][c];
      // An empty slot: fewer than m UAVs reach the cell (scenario.md: unreachable cells carry no demand).
      if (w == 0.0 || label.source < 0) continue;
      const auto i = static_cast<std::size_t>(label.source);
      const double d = label.distance;
      const Vec3 u = labels.gradient(c, label);
      ev.mass[i] += w;
      if (squared) {
        cost.add(w * d * d);
        ev.gradient[i] += (2.0 * w * d) * u;
        ev.step_scale[i] += 2.0 * w;
      } else {
        const double v = problem.speed(i);
        cost.add(w * d / v);
        ev.gradient[i] += (w / v) * u;
        ev.step_scale[i] += w / (v * std::max(d, half_cell));
      }
    }
  }
  ev.cost = cost.value();
  return ev;
}

}  // namespace ef::coverage::detail
