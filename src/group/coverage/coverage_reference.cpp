// The plain definition of J_exp (eq. (1)) and eq. (5), O(n cells log n): at every cell all UAVs
// sorted by (f_i, i), level m charged to the m-th. The independent reference for the kernel's tests.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "group/coverage/coverage_cost.hpp"
#include "group/coverage/detail/check_positions.hpp"
#include "group/coverage/detail/neumaier.hpp"
#include "group/coverage/geodesic_field.hpp"

namespace ef::coverage {

using detail::check_positions;
using detail::Neumaier;

CoverageEvaluation evaluate_coverage_reference(const CoverageProblem& problem, const std::vector<Vec3>& positions) {
  check_positions(problem, positions);
  const Grid& grid = problem.grid;
  const std::size_t n = positions.size();
  const int M = problem.levels();
  CoverageEvaluation ev;
  ev.gradient.assign(n, Vec3::Zero());
  ev.mass.assign(n, 0.0);
  ev.step_scale.assign(n, 0.0);
  double h = grid.cell_size(0);
  for (int d = 1; d < grid.dims(); ++d) h = std::min(h, grid.cell_size(d));
  // Geodesic: one single-source field per UAV (no M-best pruning), measured from the projection onto
  // the free space as the kernel does.
  std::vector<GeodesicField> fields;
  if (problem.distance == DistanceKind::geodesic)
    for (const Vec3& q : positions) fields.push_back(geodesic_field(grid, project_to_free_space(grid, q)));
  std::vector<double> f(n), dist(n);
  std::vector<int> order(n);
  Neumaier cost;
  for (std::size_t j = 0; j < grid.size(); ++j) {
    if (grid.blocked(j)) continue;
    const Vec3 c = grid.centre(j);
    for (std::size_t i = 0; i < n; ++i) {
      Vec3 pi = Vec3::Zero();
      for (int d = 0; d < grid.dims(); ++d) pi[d] = positions[i][d];
      dist[i] = fields.empty() ? (pi - c).norm() : fields[i].distance[j];
      f[i] = problem.f(i, dist[i]);
    }
    std::iota(order.begin(), order.end(), 0);
    // Euclidean: the m-th closest by f_i; geodesic: by distance (scenario.md), ties by index.
    const std::vector<double>& key = fields.empty() ? f : dist;
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key[static_cast<std::size_t>(a)] < key[static_cast<std::size_t>(b)]; });
    for (int m = 0; m < M; ++m) {
      const double w = problem.density[static_cast<std::size_t>(m)][j];
      if (w == 0.0) continue;
      const auto i = static_cast<std::size_t>(order[static_cast<std::size_t>(m)]);
      if (!std::isfinite(dist[i])) continue;  // fewer than m UAVs reach the cell
      if (!fields.empty()) {
        const double v = problem.speed(i), d = dist[i];
        const Vec3 u = fields[i].gradient[j];
        cost.add(w * f[i]);
        ev.mass[i] += w;
        ev.gradient[i] += problem.cost == CostKind::squared ? Vec3(2.0 * w * d * u) : Vec3((w / v) * u);
        ev.step_scale[i] += problem.cost == CostKind::squared ? 2.0 * w : w / (v * std::max(d, 0.5 * h));
        continue;
      }
      cost.add(w * f[i]);
      Vec3 pi = Vec3::Zero();
      for (int d = 0; d < grid.dims(); ++d) pi[d] = positions[i][d];
      ev.mass[i] += w;
      if (problem.cost == CostKind::squared) {
        ev.gradient[i] += 2.0 * w * (pi - c);
        ev.step_scale[i] += 2.0 * w;
      } else {
        const double v = problem.speed(i);
        if (dist[i] > 0.0) ev.gradient[i] += w / (v * dist[i]) * (pi - c);
        ev.step_scale[i] += w / (v * std::max(dist[i], 0.5 * h));
      }
    }
  }
  ev.cost = cost.value();
  return ev;
}

}  // namespace ef::coverage
