// The optimiser against known answers (1-D closed form, unit-square CVTs from an outside file, the
// Fejes Toth hexagon bound), its invariants (J never rises, positions stay in the domain, no NaN,
// determinism) and the quality of its default against a 50-start search.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "group/coverage/coverage_cost.hpp"
#include "group/coverage/optimiser.hpp"
#include "test_support.hpp"

using namespace ef;
using namespace ef::coverage;
using ef::coverage::testing::random_positions;
using ef::coverage::testing::random_problem;
using ef::coverage::testing::unit_grid;

namespace {

CoverageProblem uniform_problem(const Grid& grid, int levels_with_demand_only_at = 1, int levels = 1) {
  std::vector<std::vector<double>> w(static_cast<std::size_t>(levels), std::vector<double>(grid.size(), 0.0));
  std::vector<double> rates(static_cast<std::size_t>(levels), 0.0);
  w[static_cast<std::size_t>(levels_with_demand_only_at - 1)].assign(grid.size(), 1.0);
  rates[static_cast<std::size_t>(levels_with_demand_only_at - 1)] = 1.0;
  return make_coverage_problem(grid, w, rates);
}

void expect_invariants(const CoverageProblem& problem, const CoverageResult& r) {
  ASSERT_EQ(r.cost_history.size(), r.path.size());
  ASSERT_EQ(static_cast<int>(r.cost_history.size()), r.iterations + 1);
  for (std::size_t k = 1; k < r.cost_history.size(); ++k) EXPECT_LE(r.cost_history[k], r.cost_history[k - 1]);
  EXPECT_DOUBLE_EQ(r.cost, r.cost_history.back());
  EXPECT_NEAR(r.cost, evaluate_coverage_reference(problem, r.positions).cost, 1e-12 * r.cost);
  for (const auto& p : r.positions) {
    EXPECT_TRUE(p.allFinite());
    EXPECT_TRUE(problem.grid.contains(p));
    const auto cell = problem.grid.cell_of(p);  // never inside an obstacle
    ASSERT_TRUE(cell.has_value());
    EXPECT_FALSE(problem.grid.blocked(problem.grid.index((*cell)[0], (*cell)[1], (*cell)[2])));
  }
}

}  // namespace

TEST(Optimiser, OneDimensionalUniformMatchesTheClosedForm) {
  // M = 1, uniform on [0, L], n UAVs: p_i = (2i - 1) L / (2n). With k cells per UAV the grid cost
  // per unit mass is h^2 (k^2 - 1) / 12 = L^2 / (12 n^2) - h^2 / 12 exactly.
  const double L = 3.0;
  const int n = 5, cells = 3000;
  const Grid grid(1, {0, 0, 0}, {L, 0, 0}, {cells, 1, 1});
  const auto problem = uniform_problem(grid);
  Rng rng(4);
  OptimiserOptions opt;
  opt.starts = 1;
  opt.max_iterations = 3000;
  opt.tolerance = 1e-15;
  const auto r = optimise_coverage(problem, random_positions(grid, rng, n), opt);
  expect_invariants(problem, r);
  const double h = L / cells;
  // The grid cost is piecewise quadratic in p: Lloyd can stop at a discrete fixed point whose
  // regions differ from the ideal by a cell or so each; along the chain positions agree to n h and the
  // cost to O(h n / L)^2.
  EXPECT_NEAR(r.cost, L * L / (12.0 * n * n) - h * h / 12.0, 1e-3 * r.cost);
  std::vector<double> xs;
  for (const auto& p : r.positions) xs.push_back(p[0]);
  std::sort(xs.begin(), xs.end());
  for (int i = 1; i <= n; ++i) EXPECT_NEAR(xs[static_cast<std::size_t>(i - 1)], (2.0 * i - 1.0) * L / (2.0 * n), n * h);
}

TEST(Optimiser, TwoUavsWithOnlyPairDemandMeetAtTheWeightedCentroid) {
  // Only M = 2 demand: both UAVs serve every event, J = sum phi (|c - p_1|^2 ... ) is minimised with
  // both at the centroid (ERRATA note 8: a coincident optimum).
  const Grid grid = unit_grid(2, 60);
  std::vector<double> w(grid.size());
  double mass = 0.0;
  Vec3 centroid = Vec3::Zero();
  for (std::size_t j = 0; j < grid.size(); ++j) {
    const Vec3 c = grid.centre(j);
    w[j] = std::exp(-0.5 * ((c - Vec3(0.7, 0.3, 0)).squaredNorm()) / 0.04) + 0.2;
    mass += w[j];
    centroid += w[j] * c;
  }
  centroid /= mass;
  const auto problem = make_coverage_problem(grid, {std::vector<double>(grid.size(), 0.0), w}, {0.0, 1.0});
  OptimiserOptions opt;
  opt.starts = 1;
  opt.tolerance = 1e-14;
  const auto r = optimise_coverage(problem, {Vec3(0.1, 0.1, 0), Vec3(0.9, 0.8, 0)}, opt);
  expect_invariants(problem, r);
  EXPECT_LT((r.positions[0] - centroid).norm(), 1e-6);
  EXPECT_LT((r.positions[1] - centroid).norm(), 1e-6);
}

TEST(Optimiser, UnitSquareFourAndNineReachTheSquareGrids) {
  // 1/24 and 1/54 (square Voronoi cells) less the midpoint rule's d h^2 / 12 = h^2 / 6.
  const int cells = 120;
  const double h = 1.0 / cells;
  const Grid grid = unit_grid(2, cells);
  const auto problem = uniform_problem(grid);
  for (auto [n, exact] : {std::pair{4, 1.0 / 24.0}, std::pair{9, 1.0 / 54.0}}) {
    OptimiserOptions opt;
    opt.starts = 12;
    opt.tolerance = 1e-12;
    opt.max_iterations = 1000;
    Rng rng(static_cast<std::uint64_t>(n));
    const auto r = optimise_coverage(problem, random_positions(grid, rng, n), opt);
    expect_invariants(problem, r);
    EXPECT_NEAR(r.cost, exact - h * h / 6.0, 1e-3 * exact) << "n = " << n;
  }
}

TEST(Optimiser, UnitSquareMatchesTheOutsideReferenceForOneToTwelve) {
  const std::string file = std::string(EVENTFLEET_SHARED_DATA) + "/reference/unit-square-cvt.txt";
  std::ifstream in(file);
  if (!in) GTEST_SKIP() << "outside reference " << file << " not present";
  std::map<int, double> best;  // n -> E* per unit mass
  std::string line;
  while (std::getline(in, line)) {
    int n;
    double e;
    if (std::sscanf(line.c_str(), "n=%d E*=%lf", &n, &e) == 2) best[n] = e;
  }
  ASSERT_EQ(best.size(), 12u);
  const int cells = 96;
  const double h = 1.0 / cells;
  const Grid grid = unit_grid(2, cells);
  const auto problem = uniform_problem(grid);
  for (auto [n, e] : best) {
    OptimiserOptions opt;
    opt.starts = 20;
    opt.tolerance = 1e-8;
    opt.seed = 17;
    Rng rng(static_cast<std::uint64_t>(100 + n));
    const auto r = optimise_coverage(problem, random_positions(grid, rng, n), opt);
    expect_invariants(problem, r);
    // The file's value is the continuous optimum; ours is on the grid (midpoint rule h^2 / 6 lower).
    // Never meaningfully below the best known optimum, and the multi-start comes within 1 % of it.
    EXPECT_GE(r.cost + h * h / 6.0, e * (1.0 - 2e-3)) << "n = " << n;
    EXPECT_LE(r.cost + h * h / 6.0, e * (1.0 + 1e-2)) << "n = " << n;
  }
}

TEST(Optimiser, SixtyFourUavsComeCloseToTheHexagonBound) {
  // Fejes Toth: per unit mass J >= 2 G A / n with G = 5 / (36 sqrt 3) (the hexagon); the unit
  // square's boundary keeps a finite n a few percent above it.
  const int cells = 256, n = 64;
  const double h = 1.0 / cells;
  const Grid grid = unit_grid(2, cells);
  const auto problem = uniform_problem(grid);
  OptimiserOptions opt;
  opt.starts = 1;
  opt.tolerance = 1e-7;
  Rng rng(64);
  const auto r = optimise_coverage(problem, random_positions(grid, rng, n), opt);
  expect_invariants(problem, r);
  const double bound = 2.0 * 5.0 / (36.0 * std::sqrt(3.0)) / n;
  const double ratio = (r.cost + h * h / 6.0) / bound;
  EXPECT_GE(ratio, 0.99);
  EXPECT_LE(ratio, 1.06);
}

TEST(Optimiser, CostNeverRisesEvenWhenLevelDensitiesAreNotOrdered) {
  // phi_2 > phi_1 in places: the Lloyd jump alone can raise J there (ERRATA note 6).
  Rng rng(21);
  for (CostKind kind : {CostKind::squared, CostKind::travel_time}) {
    for (int rep = 0; rep < 4; ++rep) {
      const Grid grid = unit_grid(2, 40);
      const int n = 3 + rep;
      const auto problem = random_problem(grid, rng, 3, kind, n);
      OptimiserOptions opt;
      opt.starts = 2;
      opt.max_iterations = 200;
      const auto r = optimise_coverage(problem, random_positions(grid, rng, n), opt);
      expect_invariants(problem, r);
      EXPECT_GT(r.iterations, 0);
    }
  }
}

TEST(Optimiser, DegenerateStartsWork) {
  const Grid grid = unit_grid(2, 30);
  Rng rng(8);
  // Coincident starts, M = n, n = 1, and a start outside the domain (projected in).
  const auto p3 = random_problem(grid, rng, 3, CostKind::squared, 3);
  OptimiserOptions opt;
  opt.starts = 1;
  expect_invariants(p3, optimise_coverage(p3, std::vector<Vec3>(3, Vec3(0.5, 0.5, 0)), opt));
  const auto p1 = random_problem(grid, rng, 1, CostKind::squared, 1);
  const auto r1 = optimise_coverage(p1, {Vec3(2.0, -1.0, 0)}, opt);
  expect_invariants(p1, r1);
  const auto t2 = random_problem(grid, rng, 2, CostKind::travel_time, 4);
  expect_invariants(t2, optimise_coverage(t2, std::vector<Vec3>(4, Vec3(0.2, 0.2, 0)), opt));
  // A problem with no mass at all: nothing to do, converged at once.
  const auto zero = make_coverage_problem(grid, {std::vector<double>(grid.size(), 0.0)}, {1.0});
  const auto rz = optimise_coverage(zero, {Vec3(0.3, 0.3, 0), Vec3(0.6, 0.6, 0)}, opt);
  EXPECT_TRUE(rz.converged);
  EXPECT_EQ(rz.cost, 0.0);
}

TEST(Optimiser, IsDeterministic) {
  Rng rng(30);
  const Grid grid = unit_grid(2, 40);
  const auto problem = random_problem(grid, rng, 2, CostKind::squared, 5);
  const auto start = random_positions(grid, rng, 5);
  OptimiserOptions opt;
  opt.starts = 3;
  const auto a = optimise_coverage(problem, start, opt);
  const auto b = optimise_coverage(problem, start, opt);
  EXPECT_EQ(a.cost_history, b.cost_history);
  EXPECT_EQ(a.start, b.start);
}

TEST(Optimiser, DefaultLandsWithinOnePercentOfAFiftyStartSearch) {
  // 2-D, M = 3, six UAVs, starts bunched near a corner as in the paper's Fig. 3. Three random
  // instances in Release; the Debug (sanitizer) build checks the first only, to keep CI quick.
#ifdef NDEBUG
  const int instances = 3;
#else
  const int instances = 1;
#endif
  Rng rng(12345);
  for (int c = 0; c < instances; ++c) {
    const Grid grid = unit_grid(2, 32, 4.0);
    const auto problem = random_problem(grid, rng, 3, CostKind::squared, 6);
    std::vector<Vec3> start;
    for (int i = 0; i < 6; ++i) start.emplace_back(0.2 + 0.15 * (i % 3), 0.2 + 0.15 * (i / 3), 0.0);
    const auto dflt = optimise_coverage(problem, start);
    OptimiserOptions wide;
    wide.starts = 50;
    wide.seed = 999 + static_cast<std::uint64_t>(c);  // other random starts than the default's
    const auto best = optimise_coverage(problem, start, wide);
    EXPECT_LE(dflt.cost, 1.01 * best.cost) << "case " << c;
  }
}

TEST(Optimiser, PositionsStayOutOfObstacles) {
  // Uniform demand around a square obstacle in the middle of the unit square: for n = 1 the
  // unconstrained optimum is the centroid (1/2, 1/2), inside the obstacle. J is then
  // mass |p - centroid|^2 + const, so every free point scores by its distance to the centroid;
  // the result must be free and at least as good as the best free cell centre (found by brute force).
  Grid grid = unit_grid(2, 40);
  Box box;
  box.min = Vec3(0.35, 0.35, 0);
  box.max = Vec3(0.65, 0.65, 0);
  grid.block_box(box);
  const auto problem = uniform_problem(grid);
  OptimiserOptions opt;
  opt.starts = 1;
  const auto r = optimise_coverage(problem, {Vec3(0.1, 0.15, 0)}, opt);
  expect_invariants(problem, r);
  double best_centre = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < grid.size(); ++j) {
    if (grid.blocked(j)) continue;
    double cost = 0.0;  // J at the centre of cell j, summed directly
    for (std::size_t k = 0; k < grid.size(); ++k) cost += problem.density[0][k] * (grid.centre(k) - grid.centre(j)).squaredNorm();
    best_centre = std::min(best_centre, cost);
  }
  EXPECT_LE(r.cost, best_centre * (1.0 + 1e-12));
  // A start inside the obstacle is moved out before the first evaluation.
  const auto inside = optimise_coverage(problem, {Vec3(0.5, 0.52, 0)}, opt);
  expect_invariants(problem, inside);
  EXPECT_EQ(inside.path.front()[0], project_to_free_space(grid, Vec3(0.5, 0.52, 0)));
}

TEST(Optimiser, ProjectionFindsTheNearestFreeCentre) {
  // Against a scan of every free cell, from random points in and around random obstacles.
  Rng rng(77);
  for (int dims = 1; dims <= 3; ++dims) {
    Grid grid = unit_grid(dims, dims == 1 ? 50 : (dims == 2 ? 30 : 10));
    for (int b = 0; b < 3; ++b) {
      Box box;
      box.min = Vec3(rng.uniform(0, 0.6), rng.uniform(0, 0.6), rng.uniform(0, 0.6));
      box.max = box.min + Vec3(0.4, 0.4, 0.4);
      grid.block_box(box);
    }
    for (int k = 0; k < 200; ++k) {
      Vec3 p = Vec3::Zero();
      for (int d = 0; d < dims; ++d) p[d] = rng.uniform(-0.1, 1.1);
      const Vec3 q = project_to_free_space(grid, p);
      const Vec3 c = clamp_to_domain(grid, p);
      const auto cell = grid.cell_of(c);
      ASSERT_TRUE(cell.has_value());
      if (!grid.blocked(grid.index((*cell)[0], (*cell)[1], (*cell)[2]))) {
        EXPECT_EQ(q, c);
        continue;
      }
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < grid.size(); ++j)
        if (!grid.blocked(j)) best = std::min(best, (grid.centre(j) - c).norm());
      EXPECT_NEAR((q - c).norm(), best, 1e-12) << "dims " << dims;
      const auto qc = grid.cell_of(q);
      ASSERT_TRUE(qc.has_value());
      EXPECT_FALSE(grid.blocked(grid.index((*qc)[0], (*qc)[1], (*qc)[2])));
    }
  }
}

// With M = 3 levels some UAVs meet (ERRATA note 8: coincident positions can be minima), and there the
// per-UAV steps fail: a tie hands one of the pair all the mass, and no step along them lowers J, so a
// line search halves to nothing. Moving such a group as one keeps the descent going: the line search
// takes its first or second trial on nearly every iteration, and the descent ends by its tolerance,
// not by 30 halvings in a row.
TEST(Optimiser, MeetingUavsDescendAsOneInsteadOfStalling) {
  const Grid grid(2, {0, 0, 0}, {10, 10, 0}, {100, 100, 1});
  std::vector<std::vector<double>> w(3, std::vector<double>(grid.size(), 1.0));
  for (std::size_t j = 0; j < grid.size(); ++j) {
    const Vec3 c = grid.centre(j);
    w[0][j] = std::exp(-0.125 * (c - Vec3(3, 4, 0)).squaredNorm());
    w[1][j] = std::exp(-0.125 * (c - Vec3(7, 6, 0)).squaredNorm());
  }
  const auto problem = make_coverage_problem(grid, w, {0.02, 0.01, 0.005}, CostKind::travel_time,
                                             std::vector<double>(20, 1.0));
  Rng rng(12);
  OptimiserOptions opt;
  opt.starts = 1;
  const auto r = descend_coverage(problem, random_positions(grid, rng, 20), opt);
  expect_invariants(problem, r);
  bool met = false;  // the case this test is about: some pair within a cell of each other on the way
  for (const auto& step : r.path)
    for (std::size_t i = 0; i < step.size(); ++i)
      for (std::size_t j = i + 1; j < step.size(); ++j) met = met || (step[i] - step[j]).norm() <= 0.1;
  EXPECT_TRUE(met);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.iterations, opt.max_iterations);
  EXPECT_LE(r.evaluations, r.iterations + r.iterations / 4 + 5) << r.iterations << " iterations";
}
