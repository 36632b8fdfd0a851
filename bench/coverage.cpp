// One optimiser iteration's work (regions, cost and gradient) on a 1000 x 1000 grid, n = 100 UAVs,
// M = 3, squared cost: the row-sweep kernel on 1 and 2 threads against the brute-force O(n cells)
// baseline in the same run; travel_time, equal and unequal speeds, against the earlier tree. Counter bytes_per_cell: the kernel's working memory plus the problem's
// densities, per cell.
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>

#include "baseline.hpp"
#include "core/rng.hpp"
#include "group/coverage/coverage_cost.hpp"

namespace {

using namespace ef;
using namespace ef::coverage;

struct Instance {
  CoverageProblem problem;
  std::vector<Vec3> positions;
};

const Instance& instance(CostKind kind = CostKind::squared) {
  static const Instance squared = [] {
    Instance in;
    const int cells = 1000, n = 100;
    const Grid grid(2, {0, 0, 0}, {10, 10, 0}, {cells, cells, 1});
    Rng rng(2024);
    std::vector<std::vector<double>> w(3, std::vector<double>(grid.size(), 0.0));
    for (int m = 0; m < 3; ++m) {
      const Vec3 mean(rng.uniform(2, 8), rng.uniform(2, 8), 0);
      for (std::size_t j = 0; j < grid.size(); ++j)
        w[static_cast<std::size_t>(m)][j] = 0.2 + std::exp(-0.5 * (grid.centre(j) - mean).squaredNorm() / 4.0);
    }
    in.problem = make_coverage_problem(grid, w, {1.0, 0.5, 0.25});
    for (int i = 0; i < n; ++i) in.positions.emplace_back(rng.uniform(0, 10), rng.uniform(0, 10), 0.0);
    return in;
  }();
  static const Instance travel = [] {
    Instance in = squared;
    in.problem.cost = CostKind::travel_time;
    Rng rng(7);
    for (std::size_t i = 0; i < in.positions.size(); ++i) in.problem.speeds.push_back(rng.uniform(0.5, 2.0));
    return in;
  }();
  return kind == CostKind::squared ? squared : travel;
}

// The baseline: every cell looks at every UAV (and sorts them), O(n cells log n).
void BM_BruteForceIteration(benchmark::State& state) {
  const Instance& in = instance();
  double cost = 0.0;
  const ef::bench::LoopClock clock(true);
  for (auto _ : state) cost = evaluate_coverage_reference(in.problem, in.positions).cost;
  ef::bench::record_baseline("squared", clock.per_iteration(state));
  state.counters["cost"] = cost;
}
// Registered first: the kernel's baseline (time_vs_brute_force).
BENCHMARK(BM_BruteForceIteration)->Unit(benchmark::kMillisecond)->Iterations(2)->UseRealTime();

void BM_KernelIteration(benchmark::State& state) {
  const Instance& in = instance();
  const CoverageKernel kernel(in.problem, static_cast<int>(state.range(0)));
  double cost = 0.0;
  const ef::bench::LoopClock clock(true);
  for (auto _ : state) {
    const auto ev = kernel.evaluate(in.positions);
    cost = ev.cost;
    benchmark::DoNotOptimize(ev.gradient.data());
  }
  const double seconds = clock.per_iteration(state);
  ef::bench::report_vs(state, "squared", "brute_force", seconds);
  if (state.range(0) == 1)
    ef::bench::record_baseline("squared_1_thread", seconds);
  else
    ef::bench::report_vs(state, "squared_1_thread", "1_thread", seconds);
  const double cells = static_cast<double>(in.problem.grid.size());
  const double problem_bytes = static_cast<double>(in.problem.levels()) * cells * sizeof(double);
  state.counters["bytes_per_cell"] = (static_cast<double>(kernel.working_bytes(in.positions.size())) + problem_bytes) / cells;
  state.counters["cost"] = cost;
}
// CPU time is the whole process's (all kernel threads), wall time is real time.
BENCHMARK(BM_KernelIteration)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

void BM_KernelRegions(benchmark::State& state) {
  const Instance& in = instance();
  const CoverageKernel kernel(in.problem, 1);
  for (auto _ : state) benchmark::DoNotOptimize(kernel.regions(in.positions).owner.data());
}
BENCHMARK(BM_KernelRegions)->Unit(benchmark::kMillisecond);

// travel_time, the same case: args (equal speeds?, threads, method). Equal speeds: every UAV at 1 m/s
// (as the missions use it); unequal: speeds drawn in [0.5, 2]. Method 1 is the tree, the previous
// implementation, kept as the baseline in the same run.
void BM_TravelTimeIteration(benchmark::State& state) {
  CoverageProblem problem = instance(CostKind::travel_time).problem;
  const auto& positions = instance(CostKind::travel_time).positions;
  if (state.range(0) != 0) problem.speeds.assign(positions.size(), 1.0);
  const auto method = state.range(2) != 0 ? KernelMethod::tree : KernelMethod::automatic;
  const CoverageKernel kernel(problem, static_cast<int>(state.range(1)), method);
  double cost = 0.0;
  const ef::bench::LoopClock clock(true);
  for (auto _ : state) {
    const auto ev = kernel.evaluate(positions);
    cost = ev.cost;
    benchmark::DoNotOptimize(ev.gradient.data());
  }
  const double seconds = clock.per_iteration(state);
  const std::string speeds = state.range(0) != 0 ? "equal" : "unequal";
  if (method == KernelMethod::tree) {
    ef::bench::record_baseline("travel_tree_" + speeds, seconds);
  } else {
    ef::bench::report_vs(state, "travel_tree_" + speeds, "tree", seconds);
    if (state.range(1) == 1)
      ef::bench::record_baseline("travel_1_thread_" + speeds, seconds);
    else
      ef::bench::report_vs(state, "travel_1_thread_" + speeds, "1_thread", seconds);
  }
  state.counters["cost"] = cost;
}
BENCHMARK(BM_TravelTimeIteration)
    ->ArgNames({"equal", "threads", "tree"})
    ->Args({1, 1, 1})  // each baseline (the tree, then one thread) before its variants
    ->Args({1, 1, 0})
    ->Args({1, 2, 0})
    ->Args({0, 1, 1})
    ->Args({0, 1, 0})
    ->Args({0, 2, 0})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();



}  // namespace

BENCHMARK_MAIN();
