// The coverage kernel's inside (CoverageKernel::Impl), shared by its parts: the tiling and threads
// (coverage_cost.cpp), the row sweep (row_sweep.cpp; travel_time's integrand in travel_run.cpp) and
// the tree (travel_time.cpp), the previous method, kept as a baseline and a second implementation.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <memory>
#include <mutex>
#include <vector>

#include "core/vec.hpp"
#include "group/coverage/coverage_cost.hpp"
#include "group/coverage/coverage_problem.hpp"
#include "group/coverage/detail/huge_page_allocator.hpp"
#include "group/coverage/detail/neumaier.hpp"
#include "group/coverage/geodesic_field.hpp"

namespace ef::coverage {

struct CoverageKernel::Impl {
  using Neumaier = detail::Neumaier;
  template <class T>
  using HugePageAllocator = detail::HugePageAllocator<T>;

  static constexpr std::size_t kTaskCells = 4096;  // top-level tiles: the unit of work handed to threads
  static constexpr std::size_t kMaxDepth = 64;     // tree depth bound (log2 of 1e5 cells per axis is 17)
  static constexpr double kTieMargin = 1e-12;      // relative slack of the culling bound
  // A run of the row sweep stops where two UAVs' f come within kRunMargin (f + row width^2) of each
  // other: far above the rounding of f (a few 1e-16 relative), so cells past it are decided per cell.
  static constexpr double kRunMargin = 1e-11;

  struct Node {
    std::array<int, 3> a{0, 0, 0}, b{1, 1, 1};  // cell index range [a, b) per dimension
    int first_child = -1;
    int child_count = 0;
    std::array<double, 3> lo{0, 0, 0}, hi{0, 0, 0}, o{0, 0, 0};  // hull of cell centres, its centre
    double mass = 0.0;                                         // sum of phi over all levels
    std::size_t cells = 0;
    std::size_t phi_offset = 0;  // travel_time tree, leaves: the first of their densities in leaf_phi
  };

  const CoverageProblem& problem;
  int threads;
  int dims;
  int levels;
  int leaf_edge;
  bool rows;         // the row sweep (docs/coverage.md); else the tree (KernelMethod::tree)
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
  // The travel_time tree's densities, leaf by leaf in the order the leaves are visited, each leaf's
  // cells in (z, y, x) order with their M levels side by side: a leaf reads one contiguous block
  // instead of M scattered pieces of rows (the level-major arrays made the leaves wait on memory).
  std::vector<double> leaf_phi;
  // Geodesic distance: the propagation's buffers, kept between evaluations. A second thread that finds
  // them busy works in its own.
  mutable std::mutex geodesic_mutex;
  mutable GeodesicWorkspace geodesic_workspace;

  struct Scratch {
    std::vector<double> acc;  // per UAV: gx, gy, gz, step scale, mass
    std::vector<char> mark;
    std::vector<int> touched;
    std::vector<std::vector<int>> candidates;  // one list per tree depth
    std::vector<double> fmin, fmax, order_tmp;
    std::vector<double> top_f;
    std::vector<int> top_i;
    std::vector<int> row_cands;                  // row sweep: the row's candidates (UAV indices)
    std::vector<double> row_px, row_e, row_f;    // their x, (y, z) part of |c - p|^2, f at the run's start
    std::vector<double> row_s, row_t;            // 1 / speed^2 (1 for squared), t = s |c - p|^2 there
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

  // The tiling (coverage_cost.cpp): the row sweep's tiles or the tree's root, and their masses.
  Impl(const CoverageProblem& p, int t, KernelMethod method);
  Node make_node(std::array<int, 3> a, std::array<int, 3> b) const;
  void leaf_mass(int idx);
  // The travel_time tree (travel_time.cpp).
  void build_children(int idx);
  void collect_tasks(int idx);
  // Which rows carry mass, and (squared cost) the row sweep's prefix records (row_sweep.cpp).
  void build_rows();

  // f_i at squared distance d2.
  double f_of(std::size_t i, double d2) const {
    return problem.cost == CostKind::squared ? d2 : std::sqrt(d2) / problem.speed(i);
  }

  // Adds one contribution to UAV i's accumulators (as Scratch::acc), noting i as touched.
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

  // Culling: UAV i can rank <= M somewhere in the box [lo, hi] only if its smallest f over the box
  // does not exceed the M-th smallest largest-f (at every point M UAVs are at most that far). O(|parent|).
  void cull(const std::array<double, 3>& lo, const std::array<double, 3>& hi, const std::vector<int>& parent,
            const std::vector<Vec3>& p, Scratch& s, std::vector<int>& out) const;

  // The row sweep (row_sweep.cpp): a tile's rows, each planned by sweep_row and integrated by flush_row.
  void sweep_tile(int task, const std::vector<Vec3>& p, const std::vector<int>& all, Scratch& s,
                  ResponsibilityRegions* regions) const;
  void sweep_row(const Node& tile, int y, int z, std::size_t slot, const std::vector<int>& tile_cands,
                 const std::vector<Vec3>& p, Scratch& s, ResponsibilityRegions* regions) const;
  void flush_row(Scratch& s, const std::vector<Vec3>& p, ResponsibilityRegions* regions) const;
  void write_owners(const Scratch::RowPlan& plan, std::size_t run, int x, int end, ResponsibilityRegions* regions) const;
  // travel_time: one planned run of a row, integrated cell by cell (travel_run.cpp).
  void integrate_travel_run(const Scratch::RowPlan& plan, std::size_t run, int x, int end, Scratch& s,
                            const std::vector<Vec3>& p) const;

  // travel_time (travel_time.cpp): the tree with candidate culling, cell by cell at its leaves.
  int top_at(const std::vector<Vec3>& p, const std::vector<int>& cands, const double q[3], int K, double* tf,
             int* ti) const;
  void visit(int idx, const std::vector<int>& parent, std::size_t depth, const std::vector<Vec3>& p, Scratch& s,
             ResponsibilityRegions* regions) const;

  // The threads (coverage_cost.cpp): tasks handed out by guided self-scheduling, summed in a fixed order.
  void run_task(int task, const std::vector<Vec3>& p, const std::vector<int>& all, Scratch& s, TaskResult& out,
                ResponsibilityRegions* regions) const;
  CoverageEvaluation evaluate(const std::vector<Vec3>& positions, ResponsibilityRegions* regions) const;
};

}  // namespace ef::coverage
