// The coverage problem of the paper's section II on the grid: per-level densities phi_m, the cost
// kind f_i, and the UAV speeds. A pure value: the cost, gradient and optimiser are functions of it.
#pragma once

#include <optional>
#include <vector>

#include "core/grid.hpp"
#include "core/scenario.hpp"
#include "core/vec.hpp"

namespace ef::coverage {

struct CoverageProblem {
  Grid grid;
  // density[m - 1][cell] = phi_{m,j}: events that need m UAVs (scenario.md "Discretisation").
  // Zero on blocked cells. Level m counts the m-th closest UAV, so levels() <= number of UAVs.
  std::vector<std::vector<double>> density;
  CostKind cost = CostKind::squared;
  // The x in f_i(x): the straight distance, or the geodesic one around the blocked cells (2-D only;
  // the M-th closest is then by geodesic distance, scenario.md "Geodesic distance").
  DistanceKind distance = DistanceKind::euclidean;
  // speed_i of each UAV for travel_time, f_i(x) = x / speed_i (ERRATA note 7). Empty: all 1.
  std::vector<double> speeds;

  // M: the number of demand levels this problem uses.
  int levels() const { return static_cast<int>(density.size()); }
  double speed(std::size_t uav) const { return speeds.empty() ? 1.0 : speeds[uav]; }
  // f_i(x) for this problem's cost kind.
  double f(std::size_t uav, double distance) const {
    return cost == CostKind::squared ? distance * distance : distance / speed(uav);
  }
  // Sum over levels and cells of phi (the total rate).
  double total_mass() const;
};

// The normative discretisation of a scenario: phi_{m,j} = rate_m w_j / sum_j w_j, w_j = density at
// c_j (0 on blocked cells); demand entries with the same `uavs` add up.
// `max_level`: keep only the levels m <= max_level (ERRATA note 9: free UAVs cover only the demand
// they could serve); default all M. `vehicles`: the UAVs (scenario indices) whose speeds the problem
// uses, in the order their positions will be given; default the whole fleet.
CoverageProblem make_coverage_problem(const Scenario& scenario, std::optional<int> max_level = std::nullopt,
                                      const std::vector<int>& vehicles = {});

// The same from raw weights on a grid: level m gets weights[m-1] (zeroed on blocked cells) scaled
// to total rates[m-1]. A level whose weights sum to 0 carries no density.
CoverageProblem make_coverage_problem(const Grid& grid, const std::vector<std::vector<double>>& weights,
                                      const std::vector<double>& rates, CostKind cost = CostKind::squared,
                                      std::vector<double> speeds = {});

// The problem restricted to its levels m <= max_level (and at least one level).
CoverageProblem restrict_levels(const CoverageProblem& problem, int max_level);

// Projects p onto the grid's bounds in the used dimensions (unused coordinates become 0).
Vec3 clamp_to_domain(const Grid& grid, const Vec3& p);

// clamp_to_domain, then out of obstacles: a point in a blocked cell moves to the centre of the grid
// graph's nearest free cell (ef::nearest_free_cell). Points in free cells, and grids without free
// cells, are left as clamped. Cost O(R^(dims+1)) cell tests for a point R cells deep in an obstacle.
Vec3 project_to_free_space(const Grid& grid, const Vec3& p);

}  // namespace ef::coverage
