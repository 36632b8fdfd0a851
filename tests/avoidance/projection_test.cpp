// The barrier layer's velocity projection against an independent solver and the optimality conditions.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "individual/avoidance/velocity_projection.hpp"

namespace {

// Reference: Hildreth's dual coordinate ascent run to full convergence (many sweeps). False if it did not
// converge (then it is no reference).
bool reference_projection(const ef::Vec3& nominal, const std::vector<ef::Vec3>& normals,
                          const std::vector<double>& bounds, ef::Vec3& v) {
  std::vector<double> multiplier(normals.size(), 0.0);
  v = nominal;
  for (int sweep = 0; sweep < 200000; ++sweep) {
    double largest = 0.0;
    for (std::size_t k = 0; k < normals.size(); ++k) {
      const double step = std::max(-multiplier[k], bounds[k] - normals[k].dot(v));
      multiplier[k] += step;
      v += step * normals[k];
      largest = std::max(largest, std::abs(step));
    }
    if (largest < 1e-14) return true;
  }
  return false;
}

// The problem, to rerun a failure.
std::string describe(const ef::Vec3& nominal, const std::vector<ef::Vec3>& normals, const std::vector<double>& bounds) {
  std::ostringstream out;
  out.precision(17);
  out << "nominal (" << nominal.transpose() << ")";
  for (std::size_t k = 0; k < normals.size(); ++k) out << "; n (" << normals[k].transpose() << ") . v >= " << bounds[k];
  return out.str();
}

}  // namespace

TEST(Projection, MatchesAConvergedHildrethSolveOnRandomFeasibleProblems) {
  int compared = 0;      // problems with a converged reference, compared
  int several_bind = 0;  // of those, with two or more constraints binding at the optimum
  for (int trial = 0; trial < 400; ++trial) {
    // One seed per trial: a failure names the seed that regenerates its input alone.
    const std::uint64_t seed = 11000 + static_cast<std::uint64_t>(trial);
    SCOPED_TRACE("seed " + std::to_string(seed));
    ef::Rng rng(seed);
    const std::size_t m = 1 + rng.below(16);  // up to the filter's 16 constraints
    std::vector<ef::Vec3> normals;
    std::vector<double> bounds;
    // Feasible by construction: every half-space contains a random point `inside`.
    const ef::Vec3 inside(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-0.3, 0.3));
    for (std::size_t k = 0; k < m; ++k) {
      ef::Vec3 n(rng.normal(), rng.normal(), 0.3 * rng.normal());
      n.normalize();
      normals.push_back(n);
      bounds.push_back(n.dot(inside) - rng.uniform(0.0, 0.5));
    }
    const ef::Vec3 nominal(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-1, 1));
    const ef::Vec3 got = ef::avoidance::detail::project_velocity(nominal, normals, bounds);
    const std::string problem = describe(nominal, normals, bounds);
    for (std::size_t k = 0; k < m; ++k)
      ASSERT_GE(normals[k].dot(got), bounds[k] - 1e-9) << "trial " << trial << ": " << problem;
    // Optimality: no feasible point on the segment towards `inside` is closer to the nominal velocity.
    for (double t = 0.05; t <= 1.0; t += 0.05) {
      const ef::Vec3 other = got + t * (inside - got);
      EXPECT_GE((other - nominal).norm(), (got - nominal).norm() - 1e-9) << "trial " << trial << ": " << problem;
    }
    ef::Vec3 want;
    if (!reference_projection(nominal, normals, bounds, want)) continue;
    EXPECT_NEAR((got - want).norm(), 0.0, 1e-6) << "trial " << trial << ": " << problem;
    ++compared;
    int binding = 0;
    for (std::size_t k = 0; k < m; ++k) binding += std::abs(normals[k].dot(want) - bounds[k]) < 1e-9;
    several_bind += binding >= 2;
  }
  // Nearly every reference converges; the comparison must include the vertices and edges of the feasible
  // set, where the incremental method recurses.
  EXPECT_GE(compared, 380);
  EXPECT_GE(several_bind, 150);
  std::printf("[ projection ] %d compared, %d with two or more constraints binding\n", compared, several_bind);
}

TEST(Projection, LeavesASatisfiedNominalAlone) {
  const std::vector<ef::Vec3> normals{ef::Vec3(1, 0, 0), ef::Vec3(0, 1, 0)};
  const std::vector<double> bounds{-1.0, -2.0};
  const ef::Vec3 nominal(0.5, 0.25, 0.1);
  EXPECT_EQ(ef::avoidance::detail::project_velocity(nominal, normals, bounds), nominal);
  // One violated constraint: the projection onto its plane, by the closed form.
  const std::vector<double> tight{1.0, -2.0};
  const ef::Vec3 got = ef::avoidance::detail::project_velocity(nominal, normals, tight);
  EXPECT_NEAR((got - ef::Vec3(1.0, 0.25, 0.1)).norm(), 0.0, 1e-12);
}
