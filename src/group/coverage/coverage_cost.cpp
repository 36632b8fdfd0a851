// The coverage kernel and its threads: the grid cut into tasks (the row sweep's tiles, or the
// travel_time tree's nodes), the culling both share, and the tasks run by guided self-scheduling on the
// process's pool (core/parallel.hpp).
#include "group/coverage/coverage_cost.hpp"

#include <algorithm>
#include <atomic>
#include <cassert>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "core/parallel.hpp"
#include "group/coverage/detail/check_positions.hpp"
#include "group/coverage/detail/geodesic_cost.hpp"
#include "group/coverage/detail/kernel_impl.hpp"

namespace ef::coverage {

using detail::check_positions;

CoverageKernel::Impl::Impl(const CoverageProblem& p, int t, KernelMethod method)
    : problem(p), threads(std::max(1, t)) {
  const Grid& grid = problem.grid;
  dims = grid.dims();
  levels = problem.levels();
  leaf_edge = dims == 1 ? 16 : (dims == 2 ? 4 : 2);
  rows = method == KernelMethod::automatic;
  double h = 0.0;
  for (int d = 0; d < dims; ++d) h = (d == 0) ? grid.cell_size(d) : std::min(h, grid.cell_size(d));
  half_cell = 0.5 * h;
  for (int d = 0; d < 3; ++d) {
    const int cells = grid.cells()[static_cast<std::size_t>(d)];
    centre[static_cast<std::size_t>(d)].resize(static_cast<std::size_t>(cells));
    for (int j = 0; j < cells; ++j)
      centre[static_cast<std::size_t>(d)][static_cast<std::size_t>(j)] = d < dims ? grid.centre_coord(d, j) : 0.0;
  }
  if (problem.distance == DistanceKind::geodesic) {
    // No tiles or tree: one propagation per evaluation (detail/geodesic_cost.hpp).
  } else if (rows) {
    // The row sweep's tiles, about kTaskCells cells each: 64 cells wide in 2-D and 3-D (of widths
    // 32, 64, 128 and 256, 64 ran fastest on bench_coverage: fewer row starts against fewer
    // candidates per row), 512 in 1-D.
    const auto& c = grid.cells();
    const int W = std::min(c[0], dims == 1 ? 512 : 64);
    const int H = std::min(c[1], dims == 3 ? 8 : std::max(1, static_cast<int>(kTaskCells) / W));
    const int D = std::min(c[2], std::max(1, static_cast<int>(kTaskCells) / (W * H)));
    for (int z = 0; z < c[2]; z += D)
      for (int y = 0; y < c[1]; y += H)
        for (int x = 0; x < c[0]; x += W) {
          nodes.push_back(make_node({x, y, z}, {std::min(x + W, c[0]), std::min(y + H, c[1]), std::min(z + D, c[2])}));
          leaf_mass(static_cast<int>(nodes.size()) - 1);
          tasks.push_back(static_cast<int>(nodes.size()) - 1);
        }
    build_rows();
  } else {
    nodes.push_back(make_node({0, 0, 0}, grid.cells()));
    build_children(0);
    collect_tasks(0);
  }
  nodes.shrink_to_fit();
}

CoverageKernel::Impl::Node CoverageKernel::Impl::make_node(std::array<int, 3> a, std::array<int, 3> b) const {
  Node n;
  n.a = a;
  n.b = b;
  n.cells = 1;
  for (std::size_t d = 0; d < 3; ++d) {
    n.lo[d] = centre[d][static_cast<std::size_t>(a[d])];
    n.hi[d] = centre[d][static_cast<std::size_t>(b[d] - 1)];
    n.o[d] = 0.5 * (n.lo[d] + n.hi[d]);
    n.cells *= static_cast<std::size_t>(b[d] - a[d]);
  }
  return n;
}

void CoverageKernel::Impl::leaf_mass(int idx) {
  Node& nd = nodes[static_cast<std::size_t>(idx)];
  const Grid& grid = problem.grid;
  double mass = 0.0;
  for (int m = 0; m < levels; ++m) {
    const auto& phi = problem.density[static_cast<std::size_t>(m)];
    for (int z = nd.a[2]; z < nd.b[2]; ++z)
      for (int y = nd.a[1]; y < nd.b[1]; ++y)
        for (int x = nd.a[0]; x < nd.b[0]; ++x) mass += phi[grid.index(x, y, z)];
  }
  nd.mass = mass;
}

// Culling: see kernel_impl.hpp.
void CoverageKernel::Impl::cull(const std::array<double, 3>& lo, const std::array<double, 3>& hi,
                                const std::vector<int>& parent, const std::vector<Vec3>& p, Scratch& s,
                                std::vector<int>& out) const {
  out.clear();
  const std::size_t np = parent.size();
  if (static_cast<int>(np) <= levels) {
    out.assign(parent.begin(), parent.end());
    return;
  }
  s.fmin.resize(np);
  s.fmax.resize(np);
  for (std::size_t k = 0; k < np; ++k) {
    const Vec3& pi = p[static_cast<std::size_t>(parent[k])];
    double near2 = 0.0, far2 = 0.0;
    for (std::size_t d = 0; d < 3; ++d) {
      const double below = lo[d] - pi[static_cast<Eigen::Index>(d)];
      const double above = pi[static_cast<Eigen::Index>(d)] - hi[d];
      const double outside = std::max({below, above, 0.0});
      const double far = std::max(std::fabs(below), std::fabs(above));
      near2 += outside * outside;
      far2 += far * far;
    }
    s.fmin[k] = f_of(static_cast<std::size_t>(parent[k]), near2);
    s.fmax[k] = f_of(static_cast<std::size_t>(parent[k]), far2);
  }
  s.order_tmp.assign(s.fmax.begin(), s.fmax.end());
  std::nth_element(s.order_tmp.begin(), s.order_tmp.begin() + (levels - 1), s.order_tmp.end());
  const double r = s.order_tmp[static_cast<std::size_t>(levels - 1)];
  const double limit = r + kTieMargin * std::fabs(r);
  for (std::size_t k = 0; k < np; ++k)
    if (s.fmin[k] <= limit) out.push_back(parent[k]);
}

void CoverageKernel::Impl::run_task(int task, const std::vector<Vec3>& p, const std::vector<int>& all, Scratch& s,
                                    TaskResult& out, ResponsibilityRegions* regions) const {
  s.cost = Neumaier{};
  if (rows)
    sweep_tile(task, p, all, s, regions);
  else
    visit(tasks[static_cast<std::size_t>(task)], all, 0, p, s, regions);
  out.cost = s.cost;
  std::sort(s.touched.begin(), s.touched.end());
  out.uav.assign(s.touched.begin(), s.touched.end());
  out.value.resize(5 * s.touched.size());
  for (std::size_t k = 0; k < s.touched.size(); ++k) {
    const auto u = static_cast<std::size_t>(s.touched[k]);
    std::copy_n(s.acc.data() + 5 * u, 5, out.value.data() + 5 * k);
    std::fill_n(s.acc.data() + 5 * u, 5, 0.0);
    s.mark[u] = 0;
  }
  s.touched.clear();
}

CoverageEvaluation CoverageKernel::Impl::evaluate(const std::vector<Vec3>& positions,
                                                  ResponsibilityRegions* regions) const {
  if (problem.distance == DistanceKind::geodesic) {
    std::unique_lock lock(geodesic_mutex, std::try_to_lock);
    if (lock.owns_lock()) return detail::evaluate_geodesic(problem, positions, regions, geodesic_workspace);
    GeodesicWorkspace own;
    return detail::evaluate_geodesic(problem, positions, regions, own);
  }
  check_positions(problem, positions);
  const std::size_t n = positions.size();
  // Work in a copy whose unused coordinates are exactly 0, as the cell centres are.
  std::vector<Vec3> p(positions);
  for (auto& v : p)
    for (int d = dims; d < 3; ++d) v[d] = 0.0;
  std::vector<int> all(n);
  std::iota(all.begin(), all.end(), 0);
  std::vector<TaskResult> results(tasks.size());
  // A grid of 2^17 cells takes about 1 ms: smaller grids get fewer threads. Measured when each
  // evaluation started threads of its own (about 0.1 ms each; 300 x 300 cells ran at 0.26 ms on one
  // thread and 0.5 ms on two); the pool's hand-over is cheaper, and the bound was kept.
  const auto by_size = static_cast<int>(std::min<std::size_t>(std::max<std::size_t>(1, problem.grid.size() >> 17), 1 << 16));
  const int nthreads = std::min({threads, static_cast<int>(tasks.size()), by_size});
  // Guided self-scheduling: each grab takes a contiguous block of the remaining tasks, 1/(2 threads)
  // of them (at least one), so that a thread walks neighbouring tiles (adjacent in the prefix array)
  // and the last blocks are small enough to balance. Handing out single tasks in turn interleaves the
  // threads tile by tile, and cost 30 % more CPU time on 2 threads (bench_coverage).
  const std::size_t total = tasks.size();
  auto worker = [&](std::atomic<std::size_t>& next) {
    Scratch s;
    s.acc.assign(5 * n, 0.0);
    s.mark.assign(n, 0);
    s.candidates.resize(kMaxDepth);  // never resized during a visit: lists refer to each other
    std::size_t begin = next.load(std::memory_order_relaxed);
    while (begin < total) {
      const std::size_t block = std::max<std::size_t>(1, (total - begin) / (2 * static_cast<std::size_t>(nthreads)));
      if (!next.compare_exchange_weak(begin, begin + block, std::memory_order_relaxed)) continue;  // begin reloaded
      for (std::size_t t = begin; t < begin + block; ++t) run_task(static_cast<int>(t), p, all, s, results[t], regions);
      begin = next.load(std::memory_order_relaxed);
    }
  };
  std::atomic<std::size_t> next{0};
  run_parts(nthreads, [&](int) { worker(next); });
  CoverageEvaluation ev;
  ev.gradient.assign(n, Vec3::Zero());
  ev.mass.assign(n, 0.0);
  ev.step_scale.assign(n, 0.0);
  Neumaier cost;
  for (const TaskResult& r : results) {  // fixed order: the result does not depend on threads
    cost.add(r.cost.sum);
    cost.add(r.cost.comp);
    for (std::size_t k = 0; k < r.uav.size(); ++k) {
      const auto u = static_cast<std::size_t>(r.uav[k]);
      const double* v = r.value.data() + 5 * k;
      ev.gradient[u] += Vec3(v[0], v[1], v[2]);
      ev.step_scale[u] += v[3];
      ev.mass[u] += v[4];
    }
  }
  ev.cost = cost.value();
  assert(std::isfinite(ev.cost));
  return ev;
}

CoverageKernel::CoverageKernel(const CoverageProblem& problem, int threads, KernelMethod method)
    : impl_(std::make_unique<Impl>(problem, threads, method)) {
  if (problem.density.empty()) throw std::invalid_argument("coverage: a problem needs at least one level");
  for (const auto& level : problem.density)
    if (level.size() != problem.grid.size()) throw std::invalid_argument("coverage: density size != cells");
}

CoverageKernel::~CoverageKernel() = default;

CoverageEvaluation CoverageKernel::evaluate(const std::vector<Vec3>& positions) const {
  return impl_->evaluate(positions, nullptr);
}

ResponsibilityRegions CoverageKernel::regions(const std::vector<Vec3>& positions) const {
  ResponsibilityRegions r;
  r.owner.resize(static_cast<std::size_t>(impl_->levels));
  for (auto& level : r.owner) level.assign(impl_->problem.grid.size(), -1);
  impl_->evaluate(positions, &r);
  return r;
}

std::size_t CoverageKernel::working_bytes(std::size_t n_uavs) const {
  const Impl& k = *impl_;
  std::size_t bytes = k.nodes.capacity() * sizeof(Impl::Node) + (k.prefix.capacity() + k.leaf_phi.capacity()) * sizeof(double) +
                      k.tasks.capacity() * sizeof(int);
  for (const auto& c : k.centre) bytes += c.capacity() * sizeof(double);
  // Per thread: accumulators and marks for n UAVs; per task: its sparse result (bounded by n entries
  // in total per UAV touched, estimated as 8 entries per task).
  bytes += static_cast<std::size_t>(k.threads) * n_uavs * (5 * sizeof(double) + 1 + 3 * sizeof(int));
  bytes += k.tasks.size() * (sizeof(Impl::TaskResult) + 8 * (sizeof(int) + 5 * sizeof(double)));
  {
    const std::lock_guard lock(k.geodesic_mutex);
    bytes += k.geodesic_workspace.bytes();  // after the first geodesic evaluation
  }
  return bytes;
}

CoverageEvaluation evaluate_coverage(const CoverageProblem& problem, const std::vector<Vec3>& positions) {
  return CoverageKernel(problem).evaluate(positions);
}

double coverage_cost(const CoverageProblem& problem, const std::vector<Vec3>& positions) {
  return evaluate_coverage(problem, positions).cost;
}

std::vector<Vec3> coverage_gradient(const CoverageProblem& problem, const std::vector<Vec3>& positions) {
  return evaluate_coverage(problem, positions).gradient;
}

ResponsibilityRegions responsibility_regions(const CoverageProblem& problem, const std::vector<Vec3>& positions) {
  return CoverageKernel(problem).regions(positions);
}

}  // namespace ef::coverage
