// The Coverage module's optimiser (paper section II-B): descent on J_exp from given starts, with a
// line search on J_exp itself so the cost never rises (ERRATA note 6), and deterministic multi-start.
#pragma once

#include <cstdint>
#include <vector>

#include "core/vec.hpp"
#include "group/coverage/coverage_problem.hpp"

namespace ef::coverage {

struct OptimiserOptions {
  int max_iterations = 500;
  // Converged when an accepted step lowers J by at most tolerance * J, or no step along the
  // search direction lowers J any more.
  double tolerance = 1e-9;
  // Start 0 is the given positions; starts 1.. are uniform random free points drawn from `seed`.
  // The best final cost wins; costs within 1e-6 relative count as a tie, won by the lowest start. A warm start (mission re-planning) uses 1.
  int starts = 8;
  std::uint64_t seed = 1;
  int threads = 1;  // threads of the cost kernel
};

struct CoverageResult {
  std::vector<Vec3> positions;      // final positions, in the order of the starts
  double cost = 0.0;                // J_exp at `positions`
  std::vector<double> cost_history; // J at the start, then after each iteration; never rising
  std::vector<std::vector<Vec3>> path;  // the positions matching each cost_history entry
  int iterations = 0;
  int evaluations = 0;              // cost evaluations of this descent, the line search's included
  bool converged = false;
  int start = 0;                    // which start produced this result
};

// One descent from `start`: direction = the Lloyd step to the weighted centroid of each UAV's
// responsibility region (squared) or the Weiszfeld step (travel_time), i.e. -gradient_i / h_i
// per UAV, and for UAVs within a cell of each other (ERRATA note 8) the step of the group as one,
// to its mean less its summed gradient over its summed step scale; the step length starts at up to 1.3x the last accepted one (over-relaxation) and halves
// until J_exp falls. Positions are projected onto the domain and out of obstacles
// (project_to_free_space: a fleet cannot hover inside an obstacle box). Every trial is projected
// before J_exp is evaluated and accepted, so J_exp still never rises; the start is projected too
// (cost_history[0] is J at the projected start). UAVs responsible for no mass stay put.
CoverageResult descend_coverage(const CoverageProblem& problem, const std::vector<Vec3>& start,
                                const OptimiserOptions& options = {});

// The full optimiser: descend_coverage from start 0 (the given positions) and options.starts - 1
// deterministic random starts; returns the best run.
CoverageResult optimise_coverage(const CoverageProblem& problem, const std::vector<Vec3>& start,
                                 const OptimiserOptions& options = {});

// The random start number `k` (k >= 1) of optimise_coverage for n UAVs: uniform in the domain's
// bounds, redrawn (up to 100 times) while it falls in a blocked cell.
std::vector<Vec3> random_start(const Grid& grid, std::size_t n, std::uint64_t seed, int k);

}  // namespace ef::coverage
