// The barrier layer's velocity projection against an independent solver and the optimality conditions.
#include <gtest/gtest.h>

#include <vector>

#include "core/rng.hpp"
#include "individual/avoidance/safety_filter.hpp"

namespace {

// Reference: Hildreth's dual coordinate ascent run to full convergence (many sweeps).
ef::Vec3 reference_projection(const ef::Vec3& nominal, const std::vector<ef::Vec3>& normals,
                              const std::vector<double>& bounds) {
  std::vector<double> multiplier(normals.size(), 0.0);
  ef::Vec3 v = nominal;
  for (int sweep = 0; sweep < 200000; ++sweep) {
    double largest = 0.0;
    for (std::size_t k = 0; k < normals.size(); ++k) {
      const double step = std::max(-multiplier[k], bounds[k] - normals[k].dot(v));
      multiplier[k] += step;
      v += step * normals[k];
      largest = std::max(largest, std::abs(step));
    }
    if (largest < 1e-14) break;
  }
  return v;
}

}  // namespace

TEST(Projection, MatchesAConvergedHildrethSolveOnRandomFeasibleProblems) {
  ef::Rng rng(11);
  int checked = 0;
  for (int trial = 0; trial < 400; ++trial) {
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
    const ef::Vec3 got = ef::detail::project_velocity(nominal, normals, bounds);
    const ef::Vec3 want = reference_projection(nominal, normals, bounds);
    for (std::size_t k = 0; k < m; ++k) ASSERT_GE(normals[k].dot(got), bounds[k] - 1e-9) << "trial " << trial;
    EXPECT_NEAR((got - want).norm(), 0.0, 1e-6) << "trial " << trial << " m = " << m;
    // Optimality: no feasible point on the segment towards `inside` is closer to the nominal velocity.
    for (double t = 0.05; t <= 1.0; t += 0.05) {
      const ef::Vec3 other = got + t * (inside - got);
      EXPECT_GE((other - nominal).norm(), (got - nominal).norm() - 1e-9);
    }
    ++checked;
  }
  EXPECT_EQ(checked, 400);
}

TEST(Projection, LeavesASatisfiedNominalAlone) {
  const std::vector<ef::Vec3> normals{ef::Vec3(1, 0, 0), ef::Vec3(0, 1, 0)};
  const std::vector<double> bounds{-1.0, -2.0};
  const ef::Vec3 nominal(0.5, 0.25, 0.1);
  EXPECT_EQ(ef::detail::project_velocity(nominal, normals, bounds), nominal);
  // One violated constraint: the projection onto its plane, by the closed form.
  const std::vector<double> tight{1.0, -2.0};
  const ef::Vec3 got = ef::detail::project_velocity(nominal, normals, tight);
  EXPECT_NEAR((got - ef::Vec3(1.0, 0.25, 0.1)).norm(), 0.0, 1e-12);
}
