// The fast kernel against the plain definition (brute force over all UAVs per cell), the gradient
// against central finite differences, and the degenerate cases (coincident UAVs, M = n, n = 1).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "group/coverage/coverage_cost.hpp"
#include "core/cpu_features.hpp"
#include "group/coverage/detail/travel_run_sums.hpp"
#include "test_support.hpp"

using namespace ef;
using namespace ef::coverage;
using ef::coverage::testing::random_positions;
using ef::coverage::testing::random_problem;
using ef::coverage::testing::unit_grid;

namespace {

// Owner of level m at each cell by sorting all UAVs by (f_i, i): written here from the definition.
std::vector<std::vector<int>> brute_force_owners(const CoverageProblem& pr, const std::vector<Vec3>& p) {
  const Grid& g = pr.grid;
  std::vector<std::vector<int>> owner(static_cast<std::size_t>(pr.levels()), std::vector<int>(g.size(), -1));
  for (std::size_t j = 0; j < g.size(); ++j) {
    if (g.blocked(j)) continue;
    std::vector<std::pair<double, int>> ranked;
    for (std::size_t i = 0; i < p.size(); ++i) ranked.emplace_back(pr.f(i, (p[i] - g.centre(j)).norm()), static_cast<int>(i));
    std::sort(ranked.begin(), ranked.end());
    for (int m = 0; m < pr.levels(); ++m) owner[static_cast<std::size_t>(m)][j] = ranked[static_cast<std::size_t>(m)].second;
  }
  return owner;
}

void expect_same(const CoverageEvaluation& fast, const CoverageEvaluation& ref, const char* what) {
  EXPECT_NEAR(fast.cost, ref.cost, 1e-12 * ref.cost) << what;
  double scale = 0.0;
  for (const auto& g : ref.gradient) scale = std::max(scale, g.norm());
  for (std::size_t i = 0; i < ref.gradient.size(); ++i) {
    EXPECT_LE((fast.gradient[i] - ref.gradient[i]).norm(), 1e-9 * (scale + 1e-300)) << what << " uav " << i;
    EXPECT_NEAR(fast.mass[i], ref.mass[i], 1e-12) << what;
    EXPECT_NEAR(fast.step_scale[i], ref.step_scale[i], 1e-9 * (ref.step_scale[i] + 1.0)) << what;
  }
}

struct Case {
  int dims, cells, levels, n;
  CostKind cost;
  bool obstacles;
};

// The exact-tie tests' grids: unit cells on [0, cells[d]] in each used dimension (centres at k + 1/2).
struct Shape {
  int dims;
  std::array<int, 3> cells;
  int levels, n;
};

Grid unit_cells(const Shape& sh) {
  std::array<double, 3> hi{0, 0, 0};
  for (int d = 0; d < sh.dims; ++d) hi[static_cast<std::size_t>(d)] = sh.cells[static_cast<std::size_t>(d)];
  return Grid(sh.dims, {0, 0, 0}, hi, sh.cells);
}

// Moves every position to a random point of the half-integer lattice of unit_cells(sh), where distances
// to cell centres are exact and many bisectors pass through centres.
void on_half_integer_lattice(Rng& rng, const Shape& sh, std::vector<Vec3>& p) {
  for (auto& v : p)
    for (int d = 0; d < sh.dims; ++d)
      v[d] = 0.5 * static_cast<double>(rng.below(2 * static_cast<std::uint64_t>(sh.cells[static_cast<std::size_t>(d)]) + 1));
}

}  // namespace

TEST(CoverageKernel, MatchesBruteForceOnRandomInstances) {
  Rng rng(7);
  const std::vector<Case> cases = {
      {1, 200, 1, 5, CostKind::squared, false},   {1, 157, 3, 4, CostKind::squared, true},
      {2, 40, 1, 7, CostKind::squared, false},    {2, 37, 2, 6, CostKind::squared, true},
      {2, 50, 3, 12, CostKind::squared, false},   {2, 33, 3, 3, CostKind::squared, false},
      {3, 12, 2, 5, CostKind::squared, false},    {3, 9, 3, 8, CostKind::squared, true},
      {2, 40, 2, 6, CostKind::travel_time, false}, {1, 100, 2, 4, CostKind::travel_time, true},
      {3, 10, 1, 4, CostKind::travel_time, false}, {2, 64, 1, 1, CostKind::squared, false},
  };
  for (const Case& c : cases) {
    for (int rep = 0; rep < 3; ++rep) {
      Grid grid = unit_grid(c.dims, c.cells, 2.0);
      if (c.obstacles) {
        Box box;
        box.min = Vec3(0.5, 0.4, 0.3);
        box.max = Vec3(1.1, 1.5, 0.9);
        grid.block_box(box);
      }
      const auto problem = random_problem(grid, rng, c.levels, c.cost, c.n);
      const auto p = random_positions(grid, rng, c.n);
      const auto ref = evaluate_coverage_reference(problem, p);
      const std::string what = "dims " + std::to_string(c.dims) + " M " + std::to_string(c.levels) + " n " +
                               std::to_string(c.n) + (c.cost == CostKind::squared ? " squared" : " travel");
      expect_same(CoverageKernel(problem).evaluate(p), ref, what.c_str());
      EXPECT_EQ(CoverageKernel(problem).regions(p).owner, brute_force_owners(problem, p)) << what;
    }
  }
}

// 640 x 640 cells: enough for the kernel to start up to 3 threads (it gives a grid one per 2^17 cells).
TEST(CoverageKernel, ResultDoesNotDependOnThreads) {
  for (const CostKind kind : {CostKind::squared, CostKind::travel_time}) {
    Rng rng(11);
    const Grid grid = unit_grid(2, 640);
    const auto problem = random_problem(grid, rng, 3, kind, 20);
    const auto p = random_positions(grid, rng, 20);
    const auto a = CoverageKernel(problem, 1).evaluate(p);
    const auto regions = CoverageKernel(problem, 1).regions(p);
    for (const int threads : {2, 3}) {
      const auto b = CoverageKernel(problem, threads).evaluate(p);
      EXPECT_EQ(a.cost, b.cost) << threads;
      for (std::size_t i = 0; i < p.size(); ++i) {
        EXPECT_EQ(a.gradient[i], b.gradient[i]) << threads;
        EXPECT_EQ(a.mass[i], b.mass[i]) << threads;
      }
      EXPECT_EQ(CoverageKernel(problem, threads).regions(p).owner, regions.owner) << threads;
    }
  }
}

TEST(CoverageKernel, CostAgreesWithNaiveSumToOneInABillion) {
  // The outside check's way: a plain double sum in cell order, level by level.
  Rng rng(5);
  const Grid grid = unit_grid(2, 200, 4.0);
  const auto problem = random_problem(grid, rng, 3, CostKind::squared, 30);
  const auto p = random_positions(grid, rng, 30);
  const auto owner = brute_force_owners(problem, p);
  double naive = 0.0;
  for (int m = 0; m < 3; ++m)
    for (std::size_t j = 0; j < grid.size(); ++j) {
      const auto i = static_cast<std::size_t>(owner[static_cast<std::size_t>(m)][j]);
      naive += problem.density[static_cast<std::size_t>(m)][j] * (p[i] - grid.centre(j)).squaredNorm();
    }
  EXPECT_NEAR(coverage_cost(problem, p), naive, 1e-10 * naive);
}

TEST(CoverageGradient, MatchesCentralFiniteDifferences) {
  Rng rng(3);
  for (CostKind kind : {CostKind::squared, CostKind::travel_time}) {
    for (int dims = 1; dims <= 3; ++dims) {
      const Grid grid = unit_grid(dims, dims == 1 ? 400 : (dims == 2 ? 60 : 14));
      const int n = 5, levels = 3;
      const auto problem = random_problem(grid, rng, levels, kind, n);
      const auto p = random_positions(grid, rng, n);
      const CoverageKernel kernel(problem);
      const auto g = kernel.evaluate(p).gradient;
      // J on the grid is piecewise smooth in p (a cell changes owner only when p crosses a
      // bisector through its centre), so a small central step is exact up to such switches.
      const double h = 1e-6;
      double scale = 0.0;
      for (const auto& v : g) scale = std::max(scale, v.norm());
      for (int i = 0; i < n; ++i)
        for (int d = 0; d < dims; ++d) {
          auto plus = p, minus = p;
          plus[static_cast<std::size_t>(i)][d] += h;
          minus[static_cast<std::size_t>(i)][d] -= h;
          const double fd = (kernel.evaluate(plus).cost - kernel.evaluate(minus).cost) / (2 * h);
          EXPECT_NEAR(g[static_cast<std::size_t>(i)][d], fd, 2e-3 * scale)
              << "dims " << dims << " uav " << i << " d " << d << (kind == CostKind::squared ? " squared" : " travel");
        }
    }
  }
}

TEST(CoverageKernel, CoincidentPositionsAndMEqualsNGiveNoNaN) {
  Rng rng(9);
  const Grid grid = unit_grid(2, 32);
  for (CostKind kind : {CostKind::squared, CostKind::travel_time}) {
    const auto problem = random_problem(grid, rng, 3, kind, 3);
    // All three at one point, exactly on a cell centre: M = n = 3, every rank tied.
    const std::vector<Vec3> p(3, grid.centre(grid.index(5, 7)));
    const auto ev = CoverageKernel(problem).evaluate(p);
    const auto ref = evaluate_coverage_reference(problem, p);
    EXPECT_TRUE(std::isfinite(ev.cost));
    for (const auto& g : ev.gradient) EXPECT_TRUE(g.allFinite());
    expect_same(ev, ref, "coincident");
    // Ties go to the lower index: UAV 0 owns level 1, UAV 1 level 2, UAV 2 level 3.
    const auto regions = CoverageKernel(problem).regions(p);
    for (int m = 0; m < 3; ++m)
      for (int v : regions.owner[static_cast<std::size_t>(m)]) EXPECT_EQ(v, m);
  }
}

TEST(CoverageKernel, SingleUavCostIsTheSecondMomentAboutIt) {
  // n = 1, M = 1: J = sum phi |c - p|^2, independent of any ordering.
  Rng rng(1);
  const Grid grid = unit_grid(2, 50);
  const auto problem = random_problem(grid, rng, 1, CostKind::squared, 1);
  const std::vector<Vec3> p{Vec3(0.3, 0.8, 0.0)};
  double direct = 0.0;
  for (std::size_t j = 0; j < grid.size(); ++j) direct += problem.density[0][j] * (grid.centre(j) - p[0]).squaredNorm();
  EXPECT_NEAR(coverage_cost(problem, p), direct, 1e-12 * direct);
}

TEST(CoverageKernel, RejectsFewerUavsThanLevelsAndNaN) {
  Rng rng(2);
  const Grid grid = unit_grid(2, 10);
  const auto problem = random_problem(grid, rng, 3, CostKind::squared, 2);
  EXPECT_THROW(coverage_cost(problem, random_positions(grid, rng, 2)), std::invalid_argument);
  auto p = random_positions(grid, rng, 3);
  p[1][0] = std::nan("");
  EXPECT_THROW(coverage_cost(problem, p), std::invalid_argument);
}

TEST(CoverageKernel, RowSweepMatchesBruteForceWithExactTiesAcrossManyTiles) {
  // Unit cells on [0, W] x [0, H] (centres at k + 1/2) and UAVs on a half-integer lattice: distances
  // are exact, many bisectors pass exactly through cell centres (ties, decided by index), some UAVs
  // coincide or sit on a centre. Rows span several of the row sweep's tiles, in 1-D, 2-D and 3-D.
  Rng rng(44);
  for (const Shape& sh : {Shape{1, {1500, 1, 1}, 3, 9}, Shape{2, {300, 70, 1}, 3, 25}, Shape{2, {260, 40, 1}, 1, 7},
                          Shape{3, {140, 6, 5}, 2, 10}}) {
    Grid grid = unit_cells(sh);
    if (sh.dims == 2) {
      Box box;
      box.min = Vec3(100.2, 10.2, 0);
      box.max = Vec3(140.8, 30.8, 0);
      grid.block_box(box);
    }
    const auto problem = random_problem(grid, rng, sh.levels, CostKind::squared, sh.n);
    std::vector<Vec3> p(static_cast<std::size_t>(sh.n), Vec3::Zero());
    on_half_integer_lattice(rng, sh, p);
    p[1] = p[0];  // a coincident pair
    const std::string what = "dims " + std::to_string(sh.dims) + " M " + std::to_string(sh.levels);
    const CoverageKernel kernel(problem);
    expect_same(kernel.evaluate(p), evaluate_coverage_reference(problem, p), what.c_str());
    EXPECT_EQ(kernel.regions(p).owner, brute_force_owners(problem, p)) << what;
  }
}

// travel_time with one speed for every UAV (as the missions use it; the random problems above draw a
// speed per UAV): against the plain definition, on random positions and on a half-integer lattice where
// many cells are exactly tied (decided by index), in 1-D, 2-D and 3-D.
TEST(CoverageKernel, TravelTimeAtOneSpeedMatchesBruteForceWithExactTies) {
  Rng rng(45);
  for (const Shape& sh : {Shape{1, {400, 1, 1}, 3, 9}, Shape{2, {90, 70, 1}, 3, 25}, Shape{2, {60, 40, 1}, 2, 7},
                          Shape{3, {30, 12, 10}, 2, 10}}) {
    for (const bool lattice : {false, true}) {
      const Grid grid = unit_cells(sh);
      CoverageProblem problem = random_problem(grid, rng, sh.levels, CostKind::travel_time, sh.n);
      problem.speeds.assign(static_cast<std::size_t>(sh.n), 1.7);
      std::vector<Vec3> p = random_positions(grid, rng, sh.n);
      if (lattice) on_half_integer_lattice(rng, sh, p);
      p[1] = p[0];  // a coincident pair
      const std::string what = "dims " + std::to_string(sh.dims) + " M " + std::to_string(sh.levels) + (lattice ? " lattice" : " random");
      const CoverageKernel kernel(problem);
      expect_same(kernel.evaluate(p), evaluate_coverage_reference(problem, p), what.c_str());
      EXPECT_EQ(kernel.regions(p).owner, brute_force_owners(problem, p)) << what;
    }
  }
}

// travel_time with two speeds, 1 and 2, on a half-integer lattice: sqrt(4 x) / 2 = sqrt(x) exactly, so
// the Apollonius circles between a fast and a slow UAV pass exactly through many cell centres (ties,
// decided by index) and the row sweep's quadratic bounds meet them head on. Against the plain
// definition and against the tree (the earlier method, a second implementation), in 1-D, 2-D and 3-D,
// rows across several tiles; then random speeds on random positions against the tree alone.
TEST(CoverageKernel, TravelTimeWithUnequalSpeedsMatchesBruteForceAndTheTree) {
  Rng rng(46);
  int cases = 0;
  for (const Shape& sh : {Shape{1, {700, 1, 1}, 3, 9}, Shape{2, {150, 60, 1}, 3, 25}, Shape{2, {70, 40, 1}, 2, 7},
                          Shape{3, {80, 8, 6}, 2, 10}}) {
    for (const bool lattice : {true, false}) {
      const Grid grid = unit_cells(sh);
      CoverageProblem problem = random_problem(grid, rng, sh.levels, CostKind::travel_time, sh.n);
      std::vector<Vec3> p = random_positions(grid, rng, sh.n);
      problem.speeds.clear();
      for (int i = 0; i < sh.n; ++i) problem.speeds.push_back(lattice ? (rng.below(2) ? 2.0 : 1.0) : rng.uniform(0.3, 3.0));
      if (lattice) on_half_integer_lattice(rng, sh, p);
      p[1] = p[0];  // a coincident pair, at different speeds or the same
      const std::string what = "dims " + std::to_string(sh.dims) + " M " + std::to_string(sh.levels) + (lattice ? " lattice" : " random");
      const CoverageKernel sweep(problem), tree(problem, 1, KernelMethod::tree);
      const auto a = sweep.evaluate(p);
      expect_same(a, tree.evaluate(p), (what + " vs tree").c_str());
      const auto owners = sweep.regions(p).owner;
      EXPECT_EQ(owners, tree.regions(p).owner) << what;
      if (lattice) {
        expect_same(a, evaluate_coverage_reference(problem, p), what.c_str());
        EXPECT_EQ(owners, brute_force_owners(problem, p)) << what;
      }
      ++cases;
    }
  }
  EXPECT_EQ(cases, 8);
}

// The travel_time integrand's two builds give the same bits on runs of every length 1..70 (every
// remainder of the four lanes), 1..9 levels, weights with zeros, UAVs on and off the row; and both
// agree with a plain per-cell sum to rounding.
TEST(CoverageKernel, TravelRunSumsAreTheSameBitsInAvx2AndSse2) {
  Rng rng(47);
  int compared = 0;
  for (int rep = 0; rep < 400; ++rep) {
    const auto n = static_cast<std::size_t>(1 + rep % 70);
    const auto levels = static_cast<std::size_t>(1 + rng.below(9));
    std::vector<double> cx(n);
    for (std::size_t k = 0; k < n; ++k) cx[k] = 0.05 * static_cast<double>(k) + 0.025;
    std::vector<std::vector<double>> w(levels, std::vector<double>(n));
    std::vector<const double*> wp;
    std::vector<double> px(levels), e(levels);
    for (std::size_t m = 0; m < levels; ++m) {
      for (auto& v : w[m]) v = rng.below(4) == 0 ? 0.0 : rng.uniform(0.0, 2.0);
      wp.push_back(w[m].data());
      px[m] = rng.uniform(-1.0, 4.0);
      e[m] = rng.below(3) == 0 ? 0.0 : rng.uniform(0.0, 1.0);
    }
    std::vector<detail::RunSums> a(levels), b(levels);
    detail::run_sums_sse2(wp.data(), cx.data(), n, px.data(), e.data(), levels, 0.025, a.data());
    for (std::size_t m = 0; m < levels; ++m) {
      double sw = 0, sd = 0, sr = 0, srx = 0;
      for (std::size_t k = 0; k < n; ++k) {
        const double dx = px[m] - cx[k], d = std::sqrt(dx * dx + e[m]), r = w[m][k] / std::max(d, 0.025);
        sw += w[m][k];
        sd += w[m][k] * d;
        sr += r;
        srx += r * dx;
      }
      EXPECT_NEAR(a[m].w, sw, 1e-13 * (1 + sw)) << rep;
      EXPECT_NEAR(a[m].d, sd, 1e-13 * (1 + sd)) << rep;
      EXPECT_NEAR(a[m].r, sr, 1e-13 * (1 + sr)) << rep;
      EXPECT_NEAR(a[m].rx, srx, 1e-13 * (1 + std::fabs(sr))) << rep;
    }
    if (!has_avx2()) continue;
    detail::run_sums_avx2(wp.data(), cx.data(), n, px.data(), e.data(), levels, 0.025, b.data());
    for (std::size_t m = 0; m < levels; ++m) {
      EXPECT_EQ(a[m].w, b[m].w) << rep << " level " << m;
      EXPECT_EQ(a[m].d, b[m].d) << rep << " level " << m;
      EXPECT_EQ(a[m].r, b[m].r) << rep << " level " << m;
      EXPECT_EQ(a[m].rx, b[m].rx) << rep << " level " << m;
    }
    ++compared;
  }
  if (compared == 0) GTEST_SKIP() << "this processor has no AVX2: only the SSE2 build was checked";
}
