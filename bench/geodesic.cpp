// The geodesic M-nearest field (geodesic_field.hpp) at the sizes of issue 16: 200 x 200 cells, n = 20,
// M = 3, with boxes, and 1000 x 1000 cells, n = 100, M = 3, with boxes; against the Euclidean M nearest
// by brute force over all sources per cell in the same run. Then one evaluation of the coverage cost
// (J, gradient, masses; travel_time, three uniform levels) with `distance: geodesic` against the
// Euclidean kernel on the same problem. Counter ratio: geodesic time / Euclidean time (set on the
// geodesic runs, from the baseline of the same size timed just before). BM_GeodesicNearest is the
// one-shot call (it allocates its working memory every time); BM_GeodesicNearestWorkspace and the cost
// keep it between calls.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <utility>
#include <vector>

#include "core/rng.hpp"
#include "group/coverage/coverage_cost.hpp"
#include "group/coverage/coverage_problem.hpp"
#include "group/coverage/geodesic_field.hpp"

namespace {

using namespace ef;
using namespace ef::coverage;

struct Instance {
  Grid grid;
  std::vector<Vec3> sources;
};

// A square domain of `cells` per side with `boxes` random rectangles (about 15 % blocked) and n
// sources in free cells.
Instance make_instance(int cells, int n, int boxes, std::uint64_t seed) {
  Instance in;
  in.grid = Grid(2, {0, 0, 0}, {10, 10, 0}, {cells, cells, 1});
  Rng rng(seed);
  for (int b = 0; b < boxes; ++b) {
    Box box;
    const double x = rng.uniform(0, 9.5), y = rng.uniform(0, 9.5);
    box.min = Vec3(x, y, 0);
    box.max = Vec3(x + rng.uniform(0.2, 1.2), y + rng.uniform(0.2, 1.2), 0);
    in.grid.block_box(box);
  }
  while (static_cast<int>(in.sources.size()) < n) {
    const Vec3 p(rng.uniform(0, 10), rng.uniform(0, 10), 0);
    const auto c = in.grid.cell_of(p);
    if (c && !in.grid.blocked(in.grid.index((*c)[0], (*c)[1]))) in.sources.push_back(p);
  }
  return in;
}

const Instance& instance(int cells) {
  static std::map<int, Instance> cache;
  auto it = cache.find(cells);
  if (it == cache.end())
    it = cache.emplace(cells, cells == 200 ? make_instance(200, 20, 20, 16) : make_instance(1000, 100, 40, 17)).first;
  return it->second;
}

std::map<int, double> euclidean_seconds;  // per size, from the baseline run

// The baseline: each free cell looks at every source and keeps the 3 nearest (ties by index).
void BM_EuclideanNearest(benchmark::State& state) {
  const Instance& in = instance(static_cast<int>(state.range(0)));
  const Grid& g = in.grid;
  const int per_cell = 3;
  std::vector<std::pair<double, int>> best(g.size() * per_cell);
  double total = 0.0;
  int runs = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t c = 0; c < g.size(); ++c) {
      if (g.blocked(c)) continue;
      const Vec3 centre = g.centre(c);
      std::pair<double, int>* b = best.data() + c * per_cell;
      std::fill(b, b + per_cell, std::pair<double, int>(1e300, -1));
      for (std::size_t i = 0; i < in.sources.size(); ++i) {
        const std::pair<double, int> cand((in.sources[i] - centre).norm(), static_cast<int>(i));
        if (cand < b[per_cell - 1]) {
          int k = per_cell - 1;
          while (k > 0 && cand < b[k - 1]) {
            b[k] = b[k - 1];
            --k;
          }
          b[k] = cand;
        }
      }
    }
    benchmark::DoNotOptimize(best.data());
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++runs;
  }
  euclidean_seconds[static_cast<int>(state.range(0))] = total / runs;
  state.counters["cells"] = static_cast<double>(g.size());
  state.counters["sources"] = static_cast<double>(in.sources.size());
}
BENCHMARK(BM_EuclideanNearest)->Arg(200)->Arg(1000)->Unit(benchmark::kMillisecond);

void BM_GeodesicNearest(benchmark::State& state) {
  const Instance& in = instance(static_cast<int>(state.range(0)));
  double total = 0.0;
  int runs = 0;
  std::size_t bytes = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const GeodesicLabels labels = geodesic_nearest(in.grid, in.sources, 3);
    benchmark::DoNotOptimize(labels.at(0).data());
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++runs;
    bytes = labels.bytes();
  }
  const double cells = static_cast<double>(in.grid.size());
  state.counters["cells"] = cells;
  state.counters["blocked_fraction"] = 1.0 - static_cast<double>(in.grid.free_count()) / cells;
  state.counters["output_bytes_per_cell"] = static_cast<double>(bytes) / cells;
  const auto base = euclidean_seconds.find(static_cast<int>(state.range(0)));
  if (base != euclidean_seconds.end()) state.counters["ratio_to_euclidean"] = (total / runs) / base->second;
}
BENCHMARK(BM_GeodesicNearest)->Arg(200)->Arg(1000)->Unit(benchmark::kMillisecond);

// The same through a GeodesicWorkspace kept between calls (as the coverage kernel keeps one): no
// allocation and no clearance map after the first call, which is left out of the timing.
void BM_GeodesicNearestWorkspace(benchmark::State& state) {
  const Instance& in = instance(static_cast<int>(state.range(0)));
  GeodesicWorkspace workspace;
  benchmark::DoNotOptimize(workspace.nearest(in.grid, in.sources, 3).at(0).data());
  double total = 0.0;
  int runs = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(workspace.nearest(in.grid, in.sources, 3).at(0).data());
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++runs;
  }
  state.counters["working_bytes_per_cell"] = static_cast<double>(workspace.bytes()) / static_cast<double>(in.grid.size());
  const auto base = euclidean_seconds.find(static_cast<int>(state.range(0)));
  if (base != euclidean_seconds.end()) state.counters["ratio_to_euclidean"] = (total / runs) / base->second;
}
BENCHMARK(BM_GeodesicNearestWorkspace)->Arg(200)->Arg(1000)->Unit(benchmark::kMillisecond);

// The coverage problem on an instance: three uniform levels, travel_time, equal speeds.
CoverageProblem cost_problem(const Instance& in, DistanceKind distance) {
  std::vector<std::vector<double>> weights(3, std::vector<double>(in.grid.size(), 1.0));
  CoverageProblem p = make_coverage_problem(in.grid, weights, {0.5, 0.3, 0.2}, CostKind::travel_time);
  p.distance = distance;
  return p;
}

std::map<int, double> euclidean_cost_seconds;

// Mean seconds of one kernel evaluation at the instance's sources, over the benchmark's iterations.
// The kernel is built and evaluated once before them: an optimiser evaluates one kernel many times,
// and the first evaluation, which allocates the geodesic working memory, is reported on its own
// (counter first_ms).
double time_cost(benchmark::State& state, DistanceKind distance) {
  const Instance& in = instance(static_cast<int>(state.range(0)));
  const CoverageProblem problem = cost_problem(in, distance);
  const CoverageKernel kernel(problem);
  const auto first = std::chrono::steady_clock::now();
  benchmark::DoNotOptimize(kernel.evaluate(in.sources).cost);
  state.counters["first_ms"] = 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - first).count();
  double total = 0.0;
  int runs = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(kernel.evaluate(in.sources).cost);
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++runs;
  }
  return total / runs;
}

void BM_EuclideanCost(benchmark::State& state) {
  euclidean_cost_seconds[static_cast<int>(state.range(0))] = time_cost(state, DistanceKind::euclidean);
}
BENCHMARK(BM_EuclideanCost)->Arg(200)->Arg(1000)->Unit(benchmark::kMillisecond);

void BM_GeodesicCost(benchmark::State& state) {
  const double seconds = time_cost(state, DistanceKind::geodesic);
  const auto base = euclidean_cost_seconds.find(static_cast<int>(state.range(0)));
  if (base != euclidean_cost_seconds.end()) state.counters["ratio_to_euclidean"] = seconds / base->second;
}
BENCHMARK(BM_GeodesicCost)->Arg(200)->Arg(1000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
