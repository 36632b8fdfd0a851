// The coverage cost kernel: a moment tree over phi with candidate culling (see coverage_cost.hpp),
// and the plain cell-by-cell reference it is tested against.
#include "group/coverage/coverage_cost.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <numeric>
#include <stdexcept>
#include <thread>

#include <sys/mman.h>

namespace ef::coverage {

namespace {

// Compensated summation (Neumaier's variant of Kahan's): the cost is a sum of up to 1e8 positive
// terms that an outside program recomputes to 1e-9 relative.
struct Neumaier {
  double sum = 0.0, comp = 0.0;
  void add(double v) {
    const double t = sum + v;
    if (std::fabs(sum) >= std::fabs(v))
      comp += (sum - t) + v;
    else
      comp += (v - t) + sum;
    sum = t;
  }
  double value() const { return sum + comp; }
};

constexpr std::size_t kTaskCells = 4096;  // top-level tiles: the unit of work handed to threads
constexpr std::size_t kMaxDepth = 64;      // tree depth bound (log2 of 1e5 cells per axis is 17)
constexpr double kTieMargin = 1e-12;      // relative slack of the culling bound
// A run of the row sweep stops where two UAVs' f come within kRunMargin (f + row width^2) of each
// other: far above the rounding of f (a few 1e-16 relative), so cells past it are decided per cell.
constexpr double kRunMargin = 1e-11;

// Allocator for the large per-cell arrays: 2 MiB-aligned and marked for transparent huge pages
// (Linux madvise), since the kernel reads them at scattered places and 4 KiB pages would cost a
// TLB miss on most reads. Without huge pages it is a plain aligned allocation.
template <class T>
struct HugePageAllocator {
  using value_type = T;
  static constexpr std::size_t kHuge = std::size_t{2} << 20;
  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) {}
  T* allocate(std::size_t n) {
    const std::size_t bytes = (n * sizeof(T) + kHuge - 1) / kHuge * kHuge;
    void* mem = std::aligned_alloc(kHuge, bytes);
    if (mem == nullptr) throw std::bad_alloc();
    if (bytes >= kHuge) (void)madvise(mem, bytes, MADV_HUGEPAGE);  // a hint: failure is harmless
    return static_cast<T*>(mem);
  }
  void deallocate(T* p, std::size_t) { std::free(p); }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const { return true; }
};

struct Node {
  std::array<int, 3> a{0, 0, 0}, b{1, 1, 1};  // cell index range [a, b) per dimension
  int first_child = -1;
  int child_count = 0;
  std::array<double, 3> lo{0, 0, 0}, hi{0, 0, 0}, o{0, 0, 0};  // hull of cell centres, its centre
  double mass = 0.0;                                         // sum of phi over all levels
  std::size_t cells = 0;
};

void check_positions(const CoverageProblem& problem, const std::vector<Vec3>& positions) {
  if (static_cast<int>(positions.size()) < problem.levels() || positions.empty())
    throw std::invalid_argument("coverage: fewer UAVs than demand levels (M-th closest undefined)");
  if (!problem.speeds.empty() && problem.speeds.size() != positions.size())
    throw std::invalid_argument("coverage: one speed per UAV");
  for (const auto& p : positions)
    for (int d = 0; d < problem.grid.dims(); ++d)
      if (!std::isfinite(p[d])) throw std::invalid_argument("coverage: non-finite position");
  for (std::size_t i = 0; i < positions.size(); ++i)
    if (!(problem.speed(i) > 0.0) || !std::isfinite(problem.speed(i)))
      throw std::invalid_argument("coverage: speeds must be positive and finite");
}

}  // namespace

struct CoverageKernel::Impl {
  const CoverageProblem& problem;
  int threads;
  int dims;
  int levels;
  int leaf_edge;
  bool rows;         // squared cost: the row sweep (see coverage_cost.hpp); travel_time: the tree
  double half_cell;  // Weiszfeld's distance floor
  std::array<std::vector<double>, 3> centre;  // cell-centre coordinate per dimension and index
  std::vector<Node> nodes;
  std::vector<int> tasks;
  // Row prefix sums (squared cost only): for each cell c of a tile row that starts at cell a (the
  // tile's first x), record[2m + k] = sum over cells a..c of phi_m u^k, k = 0, 1, and record[2M] =
  // sum over cells a..c and all levels of phi_m u^2, with u = x - o_x the offset from the tile's
  // centre. Local offsets keep S2 - 2 u_p S1 + u_p^2 S0 free of cancellation. S2 enters the cost with
  // weight 1 whoever owns the cells, so one sum over the levels serves them all: at M = 3 a record is
  // 7 doubles, padded to 8, one cache line (the sweep reads one record per run, at scattered places).
  // Stored tile by tile, row by row (slot = task_slot[t] + row-in-tile * tile width + x - a), so a
  // tile's rows lie next to each other in memory.
  std::size_t stride = 0;                                 // doubles per record
  std::vector<double, HugePageAllocator<double>> prefix;  // [slot][stride]
  std::vector<std::size_t> task_slot;  // first slot of each task
  std::vector<std::size_t> task_row;   // first entry in row_has_mass of each task
  std::vector<char> row_has_mass;      // per tile row: whether any level has mass on it

  struct Scratch {
    std::vector<double> acc;  // per UAV: gx, gy, gz, step scale, mass
    std::vector<char> mark;
    std::vector<int> touched;
    std::vector<std::vector<int>> candidates;  // one list per tree depth
    std::vector<double> fmin, fmax, order_tmp;
    std::vector<double> top_f;
    std::vector<int> top_i;
    std::vector<int> row_cands;                  // row sweep: the row's candidates (UAV indices)
    std::vector<double> row_px, row_e, row_f;    // their x, (y, z) part of f, f at the run's start
    std::vector<int> row_top;                    // positions in row_cands of the top M, by rank
    // A planned row (sweep_row): its runs, integrated one row later so that the prefix records they
    // read, prefetched when the row is planned, have arrived by then. Two plans, used in turn.
    struct RowPlan {
      const double* P = nullptr;  // the prefix at the row's first cell
      std::size_t row = 0;        // grid index of the row's first cell
      int x0 = 0;
      double qy = 0.0, qz = 0.0;
      std::vector<int> end;       // per run: one past its last cell
      std::vector<int> owner;     // per run and rank: the UAV
      std::vector<double> up, e;  // per run and rank: its x offset from the tile centre, (y, z) part of f
      void clear() {
        end.clear();
        owner.clear();
        up.clear();
        e.clear();
      }
    };
    std::array<RowPlan, 2> plans;
    int pending = -1;  // the plan still to integrate, or -1
    Neumaier cost;
  };
  struct TaskResult {
    Neumaier cost;
    std::vector<int> uav;
    std::vector<double> value;  // 5 per entry, as Scratch::acc
  };

  Impl(const CoverageProblem& p, int t) : problem(p), threads(std::max(1, t)) {
    const Grid& grid = problem.grid;
    dims = grid.dims();
    levels = problem.levels();
    leaf_edge = dims == 1 ? 16 : (dims == 2 ? 4 : 2);
    rows = problem.cost == CostKind::squared;
    double h = 0.0;
    for (int d = 0; d < dims; ++d) h = (d == 0) ? grid.cell_size(d) : std::min(h, grid.cell_size(d));
    half_cell = 0.5 * h;
    for (int d = 0; d < 3; ++d) {
      const int cells = grid.cells()[static_cast<std::size_t>(d)];
      centre[static_cast<std::size_t>(d)].resize(static_cast<std::size_t>(cells));
      for (int j = 0; j < cells; ++j)
        centre[static_cast<std::size_t>(d)][static_cast<std::size_t>(j)] = d < dims ? grid.centre_coord(d, j) : 0.0;
    }
    if (rows) {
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
      build_prefix();
    } else {
      nodes.push_back(make_node({0, 0, 0}, grid.cells()));
      build_children(0);
      collect_tasks(0);
    }
    nodes.shrink_to_fit();
  }

  Node make_node(std::array<int, 3> a, std::array<int, 3> b) const {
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

  void build_children(int idx) {
    std::array<std::array<std::array<int, 2>, 2>, 3> parts{};
    std::array<int, 3> count{1, 1, 1};
    const Node nd = nodes[static_cast<std::size_t>(idx)];
    bool leaf = true;
    for (std::size_t d = 0; d < 3; ++d) {
      const int extent = nd.b[d] - nd.a[d];
      if (extent > leaf_edge) {
        const int mid = nd.a[d] + extent / 2;
        parts[d][0] = {nd.a[d], mid};
        parts[d][1] = {mid, nd.b[d]};
        count[d] = 2;
        leaf = false;
      } else {
        parts[d][0] = {nd.a[d], nd.b[d]};
      }
    }
    if (leaf) {
      leaf_mass(idx);
      return;
    }
    const int first = static_cast<int>(nodes.size());
    for (int z = 0; z < count[2]; ++z)
      for (int y = 0; y < count[1]; ++y)
        for (int x = 0; x < count[0]; ++x) {
          std::array<int, 3> a{parts[0][static_cast<std::size_t>(x)][0], parts[1][static_cast<std::size_t>(y)][0],
                               parts[2][static_cast<std::size_t>(z)][0]};
          std::array<int, 3> b{parts[0][static_cast<std::size_t>(x)][1], parts[1][static_cast<std::size_t>(y)][1],
                               parts[2][static_cast<std::size_t>(z)][1]};
          nodes.push_back(make_node(a, b));
        }
    const int children = count[0] * count[1] * count[2];
    nodes[static_cast<std::size_t>(idx)].first_child = first;
    nodes[static_cast<std::size_t>(idx)].child_count = children;
    for (int k = 0; k < children; ++k) build_children(first + k);
    double mass = 0.0;
    for (int k = 0; k < children; ++k) mass += nodes[static_cast<std::size_t>(first + k)].mass;
    nodes[static_cast<std::size_t>(idx)].mass = mass;
  }

  void leaf_mass(int idx) {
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

  void collect_tasks(int idx) {
    const Node& nd = nodes[static_cast<std::size_t>(idx)];
    if (nd.cells <= kTaskCells || nd.first_child < 0) {
      tasks.push_back(idx);
      return;
    }
    for (int k = 0; k < nd.child_count; ++k) collect_tasks(nd.first_child + k);
  }

  void build_prefix() {
    const Grid& grid = problem.grid;
    const auto uM = static_cast<std::size_t>(levels);
    // 2M + 1 doubles, padded to a power of two up to a cache line (8), to whole lines beyond.
    stride = 2 * uM + 1;
    stride = stride <= 8 ? std::bit_ceil(stride) : (stride + 7) / 8 * 8;
    prefix.assign(grid.size() * stride, 0.0);
    prefix.shrink_to_fit();
    std::size_t slot = 0;
    std::vector<Neumaier> s0(uM), s1(uM);
    for (int t : tasks) {
      const Node& tile = nodes[static_cast<std::size_t>(t)];
      task_slot.push_back(slot);
      task_row.push_back(row_has_mass.size());
      for (int z = tile.a[2]; z < tile.b[2]; ++z)
        for (int y = tile.a[1]; y < tile.b[1]; ++y) {
          const std::size_t row = grid.index(tile.a[0], y, z);
          // Compensated running sums: each stored prefix is within an ulp or so of the exact sum.
          std::fill(s0.begin(), s0.end(), Neumaier{});
          std::fill(s1.begin(), s1.end(), Neumaier{});
          Neumaier s2;
          for (int x = tile.a[0]; x < tile.b[0]; ++x) {
            const std::size_t cell = row + static_cast<std::size_t>(x - tile.a[0]);
            const double u = centre[0][static_cast<std::size_t>(x)] - tile.o[0];
            double* out = prefix.data() + (slot + static_cast<std::size_t>(x - tile.a[0])) * stride;
            for (std::size_t m = 0; m < uM; ++m) {
              const double w = problem.density[m][cell];
              s0[m].add(w);
              s1[m].add(w * u);
              s2.add(w * u * u);
              out[2 * m] = s0[m].value();
              out[2 * m + 1] = s1[m].value();
            }
            out[2 * uM] = s2.value();
          }
          bool mass = false;
          for (const auto& level : s0) mass = mass || level.value() != 0.0;
          row_has_mass.push_back(mass ? 1 : 0);
          slot += static_cast<std::size_t>(tile.b[0] - tile.a[0]);
        }
    }
    assert(slot == grid.size());
  }

  // f_i at squared distance d2.
  double f_of(std::size_t i, double d2) const {
    return problem.cost == CostKind::squared ? d2 : std::sqrt(d2) / problem.speed(i);
  }

  void accumulate(Scratch& s, int i, double gx, double gy, double gz, double h, double mass) const {
    const auto u = static_cast<std::size_t>(i);
    if (!s.mark[u]) {
      s.mark[u] = 1;
      s.touched.push_back(i);
    }
    double* a = s.acc.data() + 5 * u;
    a[0] += gx;
    a[1] += gy;
    a[2] += gz;
    a[3] += h;
    a[4] += mass;
  }

  // Top-K of `cands` by (f, index) at point q; returns how many were found (min(K, |cands|)).
  int top_at(const std::vector<Vec3>& p, const std::vector<int>& cands, const double q[3], int K, double* tf,
             int* ti) const {
    int cnt = 0;
    for (int i : cands) {
      const Vec3& pi = p[static_cast<std::size_t>(i)];
      const double dx = q[0] - pi[0], dy = q[1] - pi[1], dz = q[2] - pi[2];
      const double f = f_of(static_cast<std::size_t>(i), dx * dx + dy * dy + dz * dz);
      if (cnt < K || f < tf[cnt - 1]) {
        int k = cnt < K ? cnt++ : cnt - 1;
        while (k > 0 && tf[k - 1] > f) {
          tf[k] = tf[k - 1];
          ti[k] = ti[k - 1];
          --k;
        }
        tf[k] = f;
        ti[k] = i;
      }
    }
    return cnt;
  }

  // Culling: UAV i can rank <= M somewhere in the box [lo, hi] only if its smallest f over the box
  // does not exceed the M-th smallest largest-f (at every point M UAVs are at most that far). O(|parent|).
  void cull(const std::array<double, 3>& lo, const std::array<double, 3>& hi, const std::vector<int>& parent,
            const std::vector<Vec3>& p, Scratch& s, std::vector<int>& out) const {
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

  // Squared cost, one row of a tile: cells x in [tile.a[0], tile.b[0]) at fixed (y, z).
  // Along the row f_a(x) - f_b(x) = D + 2 (x_b - x_a)(x - x_q) is affine in x, so from a cell q whose
  // ordered top M (T_1 .. T_M, by (f, index)) is known, that order holds on every cell up to the
  // first x where an adjacent pair T_k, T_k+1 or an outsider j against T_M changes sign. Such a run
  // of cells is integrated in O(M) from the row prefix sums: sum phi |c - p|^2 =
  // S2 - 2 u_p S1 + (u_p^2 + e) S0 (u_p = x_p - o_x, e = the (y, z) part of |c - p|^2), and eq. (5)
  // 2 sum phi (p - c) = 2 (S0 u_p - S1, S0 (y_p - y), S0 (z_p - z)). A run stops a margin before each
  // crossing, so cells near a crossing start a run of their own and are decided there exactly, as
  // the cell-by-cell definition decides them (ties by index). Cost per row: O(C (1 + E)), C the
  // row's candidates, E the changes of the ordered top M along the row.
  // `slot`: the row's first slot in `prefix`. The row is planned here (its runs and their owners) and
  // integrated by flush_row when the next row has been planned, so that the prefix records of its runs,
  // prefetched now, are in cache by then.
  void sweep_row(const Node& tile, int y, int z, std::size_t slot, const std::vector<int>& tile_cands,
                 const std::vector<Vec3>& p, Scratch& s, ResponsibilityRegions* regions) const {
    const Grid& grid = problem.grid;
    const int M = levels;
    const auto uM = static_cast<std::size_t>(M);
    const int x0 = tile.a[0], x1 = tile.b[0];
    const std::size_t row = grid.index(x0, y, z);
    const double* P = prefix.data() + slot * stride;  // P + (x - x0) * stride: the prefix at cell x
    const double qy = centre[1][static_cast<std::size_t>(y)], qz = centre[2][static_cast<std::size_t>(z)];
    // Row culling, cull() on the row's segment: f_min = (x-distance to [lo_x, hi_x])^2 + e and
    // f_max = (x-distance to the farther end)^2 + e; keep f_min <= the M-th smallest f_max.
    const std::size_t T = tile_cands.size();
    s.fmin.resize(T);
    s.order_tmp.resize(T);
    s.top_f.resize(uM);
    double* fmin = s.fmin.data();
    double* ek = s.order_tmp.data();
    double* kth = s.top_f.data();  // the M smallest f_max, ascending
    std::size_t filled = 0;
    for (std::size_t k = 0; k < T; ++k) {
      const Vec3& pk = p[static_cast<std::size_t>(tile_cands[k])];
      const double dy = qy - pk[1], dz = qz - pk[2];
      const double e = dy * dy + dz * dz;
      const double below = tile.lo[0] - pk[0], above = pk[0] - tile.hi[0];
      const double outside = std::max({below, above, 0.0});
      const double far = std::max(std::fabs(below), std::fabs(above));
      ek[k] = e;
      fmin[k] = outside * outside + e;
      const double fmax = far * far + e;
      if (filled < uM || fmax < kth[filled - 1]) {
        std::size_t j = filled < uM ? filled++ : filled - 1;
        while (j > 0 && kth[j - 1] > fmax) {
          kth[j] = kth[j - 1];
          --j;
        }
        kth[j] = fmax;
      }
    }
    const double r = kth[uM - 1];
    const double cut = T <= uM ? std::numeric_limits<double>::infinity() : r + kTieMargin * std::fabs(r);
    s.row_cands.clear();
    s.row_px.clear();
    s.row_e.clear();
    for (std::size_t k = 0; k < T; ++k)
      if (fmin[k] <= cut) {
        s.row_cands.push_back(tile_cands[k]);
        s.row_px.push_back(p[static_cast<std::size_t>(tile_cands[k])][0]);
        s.row_e.push_back(ek[k]);
      }
    const std::size_t C = s.row_cands.size();
    s.row_f.resize(C);
    s.row_top.resize(uM);
    const double width = tile.hi[0] - tile.lo[0];
    const double grid_lo_x = grid.lo()[0], cell_x = grid.cell_size(0);
    const double ox = tile.o[0];
    const double* px = s.row_px.data();
    const double* e = s.row_e.data();
    double* f = s.row_f.data();
    int* top = s.row_top.data();
    const int plan_index = s.pending == 0 ? 1 : 0;
    Scratch::RowPlan& plan = s.plans[static_cast<std::size_t>(plan_index)];
    plan.clear();
    plan.P = P;
    plan.row = row;
    plan.x0 = x0;
    plan.qy = qy;
    plan.qz = qz;
    int x = x0;
    while (x < x1) {
      const double qx = centre[0][static_cast<std::size_t>(x)];
      // The exact order at cell x, as the cell-by-cell definition computes it.
      int cnt = 0;
      for (std::size_t k = 0; k < C; ++k) {
        const double dx = qx - px[k];
        const double fk = dx * dx + e[k];
        f[k] = fk;
        if (cnt < M || fk < f[top[cnt - 1]]) {
          int j = cnt < M ? cnt++ : cnt - 1;
          while (j > 0 && f[top[j - 1]] > fk) {
            top[j] = top[j - 1];
            --j;
          }
          top[j] = static_cast<int>(k);
        }
      }
      assert(cnt == M);
      // The run: every pair that must keep its order stays apart by more than a rounding margin.
      // Along the run every f that decides a crossing stays below 2 (f_M + width^2) (f_M = f of the
      // M-th at qx), so its rounding is far below tol. Branch-free: the tests are masks.
      const auto last_top = static_cast<std::size_t>(top[uM - 1]);
      const double f_last = f[last_top], px_last = px[last_top], e_last = e[last_top];
      const double tol = kRunMargin * (f_last + width * width);
      constexpr double inf = std::numeric_limits<double>::infinity();
      double limit = inf;
      auto bound = [&](double fa, double pxa, double ea, double fb, double pxb, double eb) {  // a before b at qx
        const double D = fa - fb;
        const double slope = 2.0 * (pxb - pxa);  // dD/dx
        const double cross = slope > 0.0 ? qx + (-tol - D) / slope : inf;
        const bool same = pxa == pxb && ea == eb;  // the same point: the same f everywhere
        return same ? inf : (D < -tol ? cross : qx);  // qx: near a tie, this cell on its own
      };
      for (std::size_t m = 0; m + 1 < uM; ++m) {
        const auto a = static_cast<std::size_t>(top[m]), b = static_cast<std::size_t>(top[m + 1]);
        limit = std::min(limit, bound(f[a], px[a], e[a], f[b], px[b], e[b]));
      }
      // Outsiders against the M-th: the top's own entries get f = inf, which bounds nothing.
      for (std::size_t m = 0; m < uM; ++m) f[top[m]] = inf;
      // Four partial minima: the divisions overlap instead of queueing behind one chain of min.
      std::array<double, 4> part{inf, inf, inf, inf};
      std::size_t k = 0;
      for (; k + 4 <= C; k += 4)
        for (std::size_t l = 0; l < 4; ++l)
          part[l] = std::min(part[l], bound(f_last, px_last, e_last, f[k + l], px[k + l], e[k + l]));
      for (; k < C; ++k) part[0] = std::min(part[0], bound(f_last, px_last, e_last, f[k], px[k], e[k]));
      limit = std::min({limit, part[0], part[1], part[2], part[3]});
      // The run is the cells from x whose centres lie before `limit`: centre_j = lo + (j + 1/2) h.
      int end = x1;
      const double guess = (limit - grid_lo_x) / cell_x - 0.5;
      if (guess < static_cast<double>(x1)) end = std::max(x + 1, static_cast<int>(std::ceil(guess)));
      while (end > x + 1 && !(centre[0][static_cast<std::size_t>(end - 1)] < limit)) --end;
      while (end < x1 && centre[0][static_cast<std::size_t>(end)] < limit) ++end;
      // The prefix record at the run's last cell is read when this row is integrated, a row from now:
      // fetch it now (the prefix array is far larger than the caches).
      const double* hiP = P + static_cast<std::size_t>(end - 1 - x0) * stride;
      __builtin_prefetch(hiP);
      if (stride > 8) __builtin_prefetch(hiP + stride - 1);
      plan.end.push_back(end);
      for (std::size_t m = 0; m < uM; ++m) {
        const auto k = static_cast<std::size_t>(top[m]);
        plan.owner.push_back(s.row_cands[k]);
        plan.up.push_back(px[k] - ox);
        plan.e.push_back(e[k]);
      }
      x = end;
    }
    flush_row(s, p, regions);
    s.pending = plan_index;
  }

  // Integrates the pending row plan, if any: each run [start, end) per level from the prefix sums,
  // sum phi |c - p|^2 = S2 - 2 u_p S1 + (u_p^2 + e) S0 and eq. (5) 2 sum phi (p - c) =
  // 2 (S0 u_p - S1, S0 (y_p - y), S0 (z_p - z)).
  void flush_row(Scratch& s, const std::vector<Vec3>& p, ResponsibilityRegions* regions) const {
    if (s.pending < 0) return;
    const Scratch::RowPlan& plan = s.plans[static_cast<std::size_t>(s.pending)];
    s.pending = -1;
    const Grid& grid = problem.grid;
    const auto uM = static_cast<std::size_t>(levels);
    const double* loP = nullptr;  // the prefix before the run (at its previous cell)
    int x = plan.x0;
    for (std::size_t r = 0; r < plan.end.size(); ++r) {
      const int end = plan.end[r];
      const double* hiP = plan.P + static_cast<std::size_t>(end - 1 - plan.x0) * stride;
      const auto run = [&](std::size_t k) { return hiP[k] - (loP ? loP[k] : 0.0); };
      double cost = run(2 * uM);  // sum phi u^2 over the run and every level
      for (std::size_t m = 0; m < uM; ++m) {
        const std::size_t at = r * uM + m;
        const int i = plan.owner[at];
        const double S0 = run(2 * m);
        if (S0 != 0.0) {
          const double S1 = run(2 * m + 1);
          const Vec3& pi = p[static_cast<std::size_t>(i)];
          const double up = plan.up[at];
          cost += (up * up + plan.e[at]) * S0 - 2.0 * up * S1;
          accumulate(s, i, 2.0 * (S0 * up - S1), 2.0 * S0 * (pi[1] - plan.qy), 2.0 * S0 * (pi[2] - plan.qz), 2.0 * S0, S0);
        }
        if (regions) {
          auto& owner = regions->owner[m];
          for (int c = x; c < end; ++c) {
            const std::size_t cell = plan.row + static_cast<std::size_t>(c - plan.x0);
            owner[cell] = grid.blocked(cell) ? -1 : i;
          }
        }
      }
      s.cost.add(cost);
      loP = hiP;
      x = end;
    }
  }

  // travel_time: the tree with candidate culling, every cell evaluated among its node's survivors.
  void visit(int idx, const std::vector<int>& parent, std::size_t depth, const std::vector<Vec3>& p, Scratch& s,
             ResponsibilityRegions* regions) const {
    const Node& nd = nodes[static_cast<std::size_t>(idx)];
    if (nd.mass == 0.0 && regions == nullptr) return;
    assert(depth < s.candidates.size());
    cull(nd.lo, nd.hi, parent, p, s, s.candidates[depth]);
    const int M = levels;
    if (nd.first_child >= 0) {
      // Children read this depth's list while writing their own: copy-free since depth differs.
      for (int k = 0; k < nd.child_count; ++k) visit(nd.first_child + k, s.candidates[depth], depth + 1, p, s, regions);
      return;
    }
    // Leaf: cell by cell among the survivors.
    const Grid& grid = problem.grid;
    s.top_f.resize(static_cast<std::size_t>(M));
    s.top_i.resize(static_cast<std::size_t>(M));
    const bool squared = problem.cost == CostKind::squared;
    for (int z = nd.a[2]; z < nd.b[2]; ++z)
      for (int y = nd.a[1]; y < nd.b[1]; ++y)
        for (int x = nd.a[0]; x < nd.b[0]; ++x) {
          const std::size_t cell = grid.index(x, y, z);
          if (grid.blocked(cell)) {
            if (regions)
              for (int m = 0; m < M; ++m) regions->owner[static_cast<std::size_t>(m)][cell] = -1;
            continue;
          }
          const double q[3] = {centre[0][static_cast<std::size_t>(x)], centre[1][static_cast<std::size_t>(y)],
                               centre[2][static_cast<std::size_t>(z)]};
          if (regions == nullptr) {
            bool any = false;
            for (int m = 0; m < M && !any; ++m) any = problem.density[static_cast<std::size_t>(m)][cell] != 0.0;
            if (!any) continue;
          }
          top_at(p, s.candidates[depth], q, M, s.top_f.data(), s.top_i.data());
          for (int m = 0; m < M; ++m) {
            const int i = s.top_i[static_cast<std::size_t>(m)];
            if (regions) regions->owner[static_cast<std::size_t>(m)][cell] = i;
            const double w = problem.density[static_cast<std::size_t>(m)][cell];
            if (w == 0.0) continue;
            const Vec3& pi = p[static_cast<std::size_t>(i)];
            const double f = s.top_f[static_cast<std::size_t>(m)];
            s.cost.add(w * f);
            const double ex = pi[0] - q[0], ey = pi[1] - q[1], ez = pi[2] - q[2];
            if (squared) {
              // eq. (5): 2 phi (p_i - q)
              accumulate(s, i, 2.0 * w * ex, 2.0 * w * ey, 2.0 * w * ez, 2.0 * w, w);
            } else {
              // ERRATA note 7 with f_i(x) = x / v_i: f_i' = 1 / v_i, times the unit vector (p_i - q)/|p_i - q|.
              const double v = problem.speed(static_cast<std::size_t>(i));
              const double d = f * v;
              const double g = d > 0.0 ? w / (v * d) : 0.0;
              accumulate(s, i, g * ex, g * ey, g * ez, w / (v * std::max(d, half_cell)), w);
            }
          }
        }
  }

  void run_task(int task, const std::vector<Vec3>& p, const std::vector<int>& all, Scratch& s, TaskResult& out,
                ResponsibilityRegions* regions) const {
    s.cost = Neumaier{};
    const int idx = tasks[static_cast<std::size_t>(task)];
    const Node& tile = nodes[static_cast<std::size_t>(idx)];
    if (rows && problem.cost == CostKind::squared) {
      if (tile.mass != 0.0 || regions != nullptr) {
        cull(tile.lo, tile.hi, all, p, s, s.candidates[0]);
        const auto t = static_cast<std::size_t>(task);
        const std::size_t width = static_cast<std::size_t>(tile.b[0] - tile.a[0]);
        std::size_t r = 0;
        for (int z = tile.a[2]; z < tile.b[2]; ++z)
          for (int y = tile.a[1]; y < tile.b[1]; ++y, ++r)
            if (regions != nullptr || row_has_mass[task_row[t] + r])
              sweep_row(tile, y, z, task_slot[t] + r * width, s.candidates[0], p, s, regions);
        flush_row(s, p, regions);
      }
    } else {
      visit(idx, all, 0, p, s, regions);
    }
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

  CoverageEvaluation evaluate(const std::vector<Vec3>& positions, ResponsibilityRegions* regions) const {
    check_positions(problem, positions);
    const std::size_t n = positions.size();
    // Work in a copy whose unused coordinates are exactly 0, as the cell centres are.
    std::vector<Vec3> p(positions);
    for (auto& v : p)
      for (int d = dims; d < 3; ++d) v[d] = 0.0;
    std::vector<int> all(n);
    std::iota(all.begin(), all.end(), 0);
    std::vector<TaskResult> results(tasks.size());
    // Starting a thread costs about 0.1 ms here, a grid of 2^17 cells about 1 ms: smaller grids get
    // fewer threads (300 x 300 cells ran at 0.26 ms on one thread and 0.5 ms on two).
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
    if (nthreads <= 1) {
      worker(next);
    } else {
      std::vector<std::thread> pool;
      for (int t = 1; t < nthreads; ++t) pool.emplace_back(worker, std::ref(next));
      worker(next);
      for (auto& th : pool) th.join();
    }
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
};

CoverageKernel::CoverageKernel(const CoverageProblem& problem, int threads)
    : impl_(std::make_unique<Impl>(problem, threads)) {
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
  std::size_t bytes = k.nodes.capacity() * sizeof(Node) + k.prefix.capacity() * sizeof(double) +
                      k.tasks.capacity() * sizeof(int);
  for (const auto& c : k.centre) bytes += c.capacity() * sizeof(double);
  // Per thread: accumulators and marks for n UAVs; per task: its sparse result (bounded by n entries
  // in total per UAV touched, estimated as 8 entries per task).
  bytes += static_cast<std::size_t>(k.threads) * n_uavs * (5 * sizeof(double) + 1 + 3 * sizeof(int));
  bytes += k.tasks.size() * (sizeof(Impl::TaskResult) + 8 * (sizeof(int) + 5 * sizeof(double)));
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
  std::vector<double> f(n), dist(n);
  std::vector<int> order(n);
  Neumaier cost;
  for (std::size_t j = 0; j < grid.size(); ++j) {
    if (grid.blocked(j)) continue;
    const Vec3 c = grid.centre(j);
    for (std::size_t i = 0; i < n; ++i) {
      Vec3 pi = Vec3::Zero();
      for (int d = 0; d < grid.dims(); ++d) pi[d] = positions[i][d];
      dist[i] = (pi - c).norm();
      f[i] = problem.f(i, dist[i]);
    }
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return f[static_cast<std::size_t>(a)] < f[static_cast<std::size_t>(b)]; });
    for (int m = 0; m < M; ++m) {
      const double w = problem.density[static_cast<std::size_t>(m)][j];
      if (w == 0.0) continue;
      const auto i = static_cast<std::size_t>(order[static_cast<std::size_t>(m)]);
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
