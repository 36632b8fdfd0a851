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
//
// Method (squared cost, the row sweep): the grid is cut into tiles (64 x 64 cells in 2-D) and each
// tile keeps only the UAVs that can rank <= M somewhere in it (those whose nearest distance to the
// tile does not exceed the M-th smallest farthest distance), and each row of a tile only those that
// can rank <= M on the row. Along a row, |q - p_a|^2 - |q - p_b|^2 is affine in x, so the ordered
// top M found exactly at one cell holds up to the first x where an adjacent pair of it, or an
// outsider against the M-th, changes sign: a run of cells, integrated in O(M) from compensated
// per-row prefix sums of phi_m, phi_m u per level and phi u^2 over all levels (u = x about the tile's
// centre): sum phi |c - p|^2 = S2 - 2 u_p S1 + (u_p^2 + e) S0, and eq. (5) likewise. A run stops a
// rounding margin short of every crossing, so cells at a crossing are decided on their own exactly
// as the cell-by-cell definition decides them (ties by index).
// Cost: O(n) per tile + O(C_t) per row + O(C_r M) per run, C_t and C_r the tile's and the row's
// surviving candidates; the runs number rows + boundary crossings of the ordered order-M diagram,
// about O(rows + B) for B boundary cells, not O(n cells). Memory: 2 M + 1 doubles per cell, padded
// to a cache line (8 doubles at M = 3). Each row is planned (its runs) and integrated one row later,
// so that the one prefix record each run reads has been prefetched a row ahead.
// travel_time (f_i = x / speed_i) orders are not affine along a row, so it uses a 2^N-ary tree
// with the same culling per node and evaluates every cell among its leaf's survivors: O(cells C).
//
// Sums run in a fixed order (tiles in order, each compensated (Neumaier)), so a result does not
// depend on the thread count and agrees with a plain cell-by-cell sum to about 1e-12 relative.
class CoverageKernel {
 public:
  explicit CoverageKernel(const CoverageProblem& problem, int threads = 1);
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
