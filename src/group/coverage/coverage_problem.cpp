// Building coverage problems from scenarios (the normative discretisation of scenario.md).
#include "group/coverage/coverage_problem.hpp"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <limits>
#include <cassert>
#include <cmath>
#include <stdexcept>

#include "core/grid_graph.hpp"

namespace ef::coverage {

double CoverageProblem::total_mass() const {
  double total = 0.0;
  for (const auto& level : density)
    for (double v : level) total += v;
  return total;
}

namespace {

// Scales w to sum to `rate`, summing in cell order (the fixed order an outside check can repeat).
void normalise(std::vector<double>& w, double rate) {
  double sum = 0.0;
  for (double v : w) sum += v;
  if (!(sum > 0.0) || !std::isfinite(sum)) {
    std::fill(w.begin(), w.end(), 0.0);
    return;
  }
  for (double& v : w) v = rate * v / sum;
}

}  // namespace

CoverageProblem make_coverage_problem(const Scenario& scenario, std::optional<int> max_level,
                                      const std::vector<int>& vehicles) {
  const Grid& grid = scenario.grid;
  int levels = scenario.max_uavs();
  if (max_level) levels = std::min(levels, *max_level);
  levels = std::max(levels, 1);
  CoverageProblem problem;
  problem.grid = grid;
  problem.cost = scenario.cost;
  problem.distance = scenario.distance;
  problem.density.assign(static_cast<std::size_t>(levels), std::vector<double>(grid.size(), 0.0));
  for (const DemandEntry& entry : scenario.demand) {
    if (entry.uavs < 1 || entry.uavs > levels) continue;
    std::vector<double> w(grid.size(), 0.0);
    for (std::size_t j = 0; j < grid.size(); ++j)
      if (!grid.blocked(j)) w[j] = entry.density.at(grid.centre(j), grid.dims());
    normalise(w, entry.rate);
    auto& level = problem.density[static_cast<std::size_t>(entry.uavs - 1)];
    for (std::size_t j = 0; j < grid.size(); ++j) level[j] += w[j];
  }
  std::vector<int> ids = vehicles;
  if (ids.empty())
    for (int i = 0; i < static_cast<int>(scenario.vehicles.size()); ++i) ids.push_back(i);
  problem.speeds.clear();
  for (int i : ids) {
    if (i < 0 || i >= static_cast<int>(scenario.vehicles.size()))
      throw std::out_of_range("make_coverage_problem: vehicle index out of range");
    problem.speeds.push_back(scenario.vehicles[static_cast<std::size_t>(i)].speed);
  }
  return problem;
}

CoverageProblem make_coverage_problem(const Grid& grid, const std::vector<std::vector<double>>& weights,
                                      const std::vector<double>& rates, CostKind cost, std::vector<double> speeds) {
  if (weights.size() != rates.size() || weights.empty())
    throw std::invalid_argument("make_coverage_problem: one rate per weight level, at least one level");
  CoverageProblem problem;
  problem.grid = grid;
  problem.cost = cost;
  problem.speeds = std::move(speeds);
  for (std::size_t m = 0; m < weights.size(); ++m) {
    if (weights[m].size() != grid.size()) throw std::invalid_argument("make_coverage_problem: weights size != cells");
    std::vector<double> w = weights[m];
    for (std::size_t j = 0; j < w.size(); ++j) {
      if (!std::isfinite(w[j]) || w[j] < 0.0) throw std::invalid_argument("make_coverage_problem: bad weight");
      if (grid.blocked(j)) w[j] = 0.0;
    }
    normalise(w, rates[m]);
    problem.density.push_back(std::move(w));
  }
  return problem;
}

CoverageProblem restrict_levels(const CoverageProblem& problem, int max_level) {
  CoverageProblem out = problem;
  const int keep = std::clamp(max_level, 1, std::max(1, problem.levels()));
  if (static_cast<int>(out.density.size()) > keep) out.density.resize(static_cast<std::size_t>(keep));
  return out;
}

Vec3 clamp_to_domain(const Grid& grid, const Vec3& p) {
  Vec3 q = Vec3::Zero();
  for (int d = 0; d < grid.dims(); ++d) {
    const double v = std::isfinite(p[d]) ? p[d] : 0.5 * (grid.lo()[static_cast<std::size_t>(d)] + grid.hi()[static_cast<std::size_t>(d)]);
    q[d] = std::clamp(v, grid.lo()[static_cast<std::size_t>(d)], grid.hi()[static_cast<std::size_t>(d)]);
  }
  return q;
}

Vec3 project_to_free_space(const Grid& grid, const Vec3& p) {
  const Vec3 q = clamp_to_domain(grid, p);
  const auto home = grid.cell_of(q);
  if (!home || !grid.blocked(grid.index((*home)[0], (*home)[1], (*home)[2]))) return q;
  const std::size_t cell = nearest_free_cell(grid, q);
  return cell < grid.size() ? grid.centre(cell) : q;
}

}  // namespace ef::coverage
