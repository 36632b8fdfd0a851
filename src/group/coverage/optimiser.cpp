// Coverage optimiser: monotone descent on J_exp with Lloyd/Weiszfeld directions and multi-start.
#include "group/coverage/optimiser.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/rng.hpp"
#include "group/coverage/coverage_cost.hpp"

namespace ef::coverage {

namespace {

constexpr double kMaxStep = 1.3;  // over-relaxation cap, checked against J like every step
constexpr int kMaxHalvings = 30;
constexpr double kSameMinimum = 1e-6;  // relative cost gap below which two runs count as one minimum

std::vector<Vec3> projected(const Grid& grid, const std::vector<Vec3>& p) {
  std::vector<Vec3> out(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) out[i] = project_to_free_space(grid, p[i]);
  return out;
}

// Groups UAVs closer than `radius` (single linkage); returns a representative per UAV and whether
// any group has two or more members. O(n^2), run once per iteration.
bool find_clusters(const std::vector<Vec3>& p, double radius, std::vector<int>& rep) {
  const std::size_t n = p.size();
  rep.resize(n);
  for (std::size_t i = 0; i < n; ++i) rep[i] = static_cast<int>(i);
  auto root = [&](int i) {
    while (rep[static_cast<std::size_t>(i)] != i) i = rep[static_cast<std::size_t>(i)] = rep[static_cast<std::size_t>(rep[static_cast<std::size_t>(i)])];
    return i;
  };
  bool any = false;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      if ((p[i] - p[j]).squaredNorm() <= radius * radius) {
        const int a = root(static_cast<int>(i)), b = root(static_cast<int>(j));
        if (a != b) rep[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
        any = true;
      }
  for (std::size_t i = 0; i < n; ++i) rep[i] = root(static_cast<int>(i));
  return any;
}

}  // namespace

std::vector<Vec3> random_start(const Grid& grid, std::size_t n, std::uint64_t seed, int k) {
  Rng rng = Rng(seed).split(static_cast<std::uint64_t>(k) * 0x9E37u + 0x51u);
  std::vector<Vec3> out(n, Vec3::Zero());
  for (auto& p : out) {
    for (int attempt = 0; attempt < 100; ++attempt) {
      for (int d = 0; d < grid.dims(); ++d)
        p[d] = rng.uniform(grid.lo()[static_cast<std::size_t>(d)], grid.hi()[static_cast<std::size_t>(d)]);
      const auto cell = grid.cell_of(p);
      if (cell && !grid.blocked(grid.index((*cell)[0], (*cell)[1], (*cell)[2]))) break;
    }
  }
  return out;
}

CoverageResult descend_coverage(const CoverageProblem& problem, const std::vector<Vec3>& start,
                                const OptimiserOptions& options) {
  const Grid& grid = problem.grid;
  const CoverageKernel kernel(problem, options.threads);
  CoverageResult result;
  std::vector<Vec3> p = projected(grid, start);
  CoverageEvaluation ev = kernel.evaluate(p);
  result.evaluations = 1;
  result.cost_history.push_back(ev.cost);
  result.path.push_back(p);
  double step = 1.0;
  const std::size_t n = p.size();
  std::vector<Vec3> direction(n), trial(n);
  std::vector<int> rep;
  double cluster_radius = grid.cell_size(0);
  for (int d = 1; d < grid.dims(); ++d) cluster_radius = std::min(cluster_radius, grid.cell_size(d));
  std::vector<Vec3> mean(n), grad(n);
  std::vector<double> scale(n), members(n);
  for (int it = 0; it < options.max_iterations; ++it) {
    // Per-UAV scaled descent direction: -g_i / h_i (the jump to the weighted centroid, eq. (5)).
    double longest = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      direction[i] = ev.step_scale[i] > 0.0 ? Vec3(-ev.gradient[i] / ev.step_scale[i]) : Vec3(Vec3::Zero());
      longest = std::max(longest, direction[i].norm());
    }
    // Near-coincident UAVs (ERRATA note 8): J is not differentiable where they meet, and split
    // per-UAV steps zig-zag there (a tie hands one of them all the mass), so that no step along them
    // lowers J. A group moves as one instead: each member towards the group's mean less the group's
    // summed gradient over its summed step scale, where all of them meet at a full step.
    if (find_clusters(p, cluster_radius, rep)) {
      std::fill(mean.begin(), mean.end(), Vec3::Zero());
      std::fill(grad.begin(), grad.end(), Vec3::Zero());
      std::fill(scale.begin(), scale.end(), 0.0);
      std::fill(members.begin(), members.end(), 0.0);
      for (std::size_t i = 0; i < n; ++i) {
        const auto r = static_cast<std::size_t>(rep[i]);
        mean[r] += p[i];
        grad[r] += ev.gradient[i];
        scale[r] += ev.step_scale[i];
        members[r] += 1.0;
      }
      longest = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        const auto r = static_cast<std::size_t>(rep[i]);
        if (members[r] >= 2.0) {
          const Vec3 centre = mean[r] / members[r];
          direction[i] = (scale[r] > 0.0 ? Vec3(centre - grad[r] / scale[r]) : centre) - p[i];
        }
        longest = std::max(longest, direction[i].norm());
      }
    }
    if (!(longest > 0.0)) {
      result.converged = true;
      break;
    }
    double alpha = std::min(kMaxStep, 1.5 * step);
    bool accepted = false;
    CoverageEvaluation next;
    for (int h = 0; h < kMaxHalvings; ++h, alpha *= 0.5) {
      for (std::size_t i = 0; i < n; ++i) trial[i] = project_to_free_space(grid, p[i] + alpha * direction[i]);
      next = kernel.evaluate(trial);
      ++result.evaluations;
      if (next.cost < ev.cost) {  // ERRATA note 6: accept only what lowers J_exp itself
        accepted = true;
        break;
      }
    }
    if (!accepted) {
      result.converged = true;  // no descent left along the direction: a stationary point on the grid
      break;
    }
    step = alpha;
    const double decrease = ev.cost - next.cost;
    p = trial;
    ev = std::move(next);
    result.cost_history.push_back(ev.cost);
    result.path.push_back(p);
    result.iterations = it + 1;
    if (decrease <= options.tolerance * std::fabs(result.cost_history[result.cost_history.size() - 2])) {
      result.converged = true;
      break;
    }
  }
  result.positions = p;
  result.cost = ev.cost;
  return result;
}

CoverageResult optimise_coverage(const CoverageProblem& problem, const std::vector<Vec3>& start,
                                 const OptimiserOptions& options) {
  if (options.starts < 1) throw std::invalid_argument("optimise_coverage: starts must be at least 1");
  if (options.max_iterations < 0) throw std::invalid_argument("optimise_coverage: max_iterations must be >= 0");
  CoverageResult best = descend_coverage(problem, start, options);
  for (int k = 1; k < options.starts; ++k) {
    CoverageResult run = descend_coverage(problem, random_start(problem.grid, start.size(), options.seed, k), options);
    run.start = k;
    // Another start must be better by more than the solver's resolution: the same minimum reached
    // from elsewhere keeps the fleet's own start (and its path from the real starts).
    if (run.cost < best.cost * (1.0 - kSameMinimum)) best = std::move(run);
  }
  return best;
}

}  // namespace ef::coverage
