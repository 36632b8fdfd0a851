// The cost J_exp (eq. (1), discretised per scenario.md), its gradient (eq. (5); ERRATA note 7 for
// general f_i) and the responsibility regions Z_i^m, from positions and the problem alone.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "core/vec.hpp"
#include "group/coverage/coverage_problem.hpp"

namespace ef::coverage {

// Everything one evaluation yields for positions p.
struct CoverageEvaluation {
  double cost = 0.0;            // J_exp(p)
  std::vector<Vec3> gradient;   // dJ_exp/dp_i
  std::vector<double> mass;     // sum_m of phi_m over Z_i^m: the mass UAV i is responsible for
  // Per-UAV step scale h_i: the step p_i - gradient_i / h_i is the Lloyd step (weighted centroid of
  // the union of Z_i^m; h_i = 2 mass_i) for squared and the Weiszfeld step for travel_time
  // (h_i = sum phi / (speed_i max(d, cell/2))). 0 when UAV i is responsible for no mass.
  std::vector<double> step_scale;
};

// Z_i^m on the grid: owner[m - 1][cell] = i when UAV i is the m-th closest to the cell's centre by
// f_i (ties by index); -1 on blocked cells.
struct ResponsibilityRegions {
  std::vector<std::vector<int>> owner;
  int levels() const { return static_cast<int>(owner.size()); }
};

// The fast evaluator. Built once per problem (it precomputes per-row prefix sums of phi), then
// evaluated at any number of positions. Holds a reference to `problem`, which must outlive it.
// Method, cost and memory: docs/coverage.md. A result does not depend on the thread count.
// How the kernel walks the grid (docs/coverage.md): `automatic` is the row sweep, for both costs;
// `tree` is the earlier 2^dims-ary tree with per-cell ranking at its leaves, slower, kept as the
// benchmarks' baseline and as a second implementation for the tests. Both give the same regions and
// the same cost, gradient and step scales to rounding.
enum class KernelMethod { automatic, tree };

class CoverageKernel {
 public:
  explicit CoverageKernel(const CoverageProblem& problem, int threads = 1,
                          KernelMethod method = KernelMethod::automatic);
  ~CoverageKernel();
  CoverageKernel(const CoverageKernel&) = delete;
  CoverageKernel& operator=(const CoverageKernel&) = delete;

  // Cost, gradient, masses and step scales at `positions` (one per UAV, at least levels() of them).
  CoverageEvaluation evaluate(const std::vector<Vec3>& positions) const;
  ResponsibilityRegions regions(const std::vector<Vec3>& positions) const;
  // Bytes the kernel holds besides the problem itself (tree, moments, per-thread scratch for n UAVs).
  std::size_t working_bytes(std::size_t n_uavs) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One-shot conveniences (each builds a kernel; use CoverageKernel for repeated evaluations).
CoverageEvaluation evaluate_coverage(const CoverageProblem& problem, const std::vector<Vec3>& positions);
double coverage_cost(const CoverageProblem& problem, const std::vector<Vec3>& positions);
std::vector<Vec3> coverage_gradient(const CoverageProblem& problem, const std::vector<Vec3>& positions);
ResponsibilityRegions responsibility_regions(const CoverageProblem& problem, const std::vector<Vec3>& positions);

// The plain definition, O(n cells log n): at every cell sort all UAVs by (f_i, i) and charge level m
// to the m-th. The independent reference for tests and the benchmark's baseline.
CoverageEvaluation evaluate_coverage_reference(const CoverageProblem& problem, const std::vector<Vec3>& positions);

}  // namespace ef::coverage
