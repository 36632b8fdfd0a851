// The barrier layer's velocity projection (see velocity_projection.hpp): Seidel's incremental method,
// exact, and Hildreth's method where the constraints cannot all hold.
#include "individual/avoidance/velocity_projection.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

namespace ef::avoidance {

namespace {
constexpr int kSolverSweeps = 60;          // Hildreth sweeps at most (a few constraints converge in a few)
constexpr double kSolverTolerance = 1e-7;  // m/s

// min |v - v_nom|^2 subject to normal_k . v >= bound_k, exactly, by the incremental (Seidel) method that
// RVO2's linear programs use (van den Berg, Guy, Lin, Manocha, "Reciprocal n-body collision avoidance",
// ISRR 2009; R. Seidel, Discrete Comput. Geom. 6, 1991): the constraints are added one at a time; if the
// optimum so far violates the new one, the new optimum lies on its plane and is the optimum of the same
// problem restricted to that plane with the earlier constraints (a 2-D problem, solved the same way down
// to a 1-D one on a line, an interval clamp). The objective is strictly convex, so the optimum is unique
// and this recursion is exact. Expected O(m) for m constraints, O(m^3) at worst. Returns false when the
// constraints cannot all hold (then no v meets them).
constexpr double kSatisfied = 1e-10;  // m/s: a constraint met to this counts as met

// On the line x = point + t direction (|direction| = 1): the x nearest `target` that meets constraints[l]
// for l < count.
bool solve_line(const Vec3& point, const Vec3& direction, const Vec3& target, std::span<const HalfSpace> constraints,
                std::size_t count, Vec3& out) {
  double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
  for (std::size_t l = 0; l < count; ++l) {
    const double along = constraints[l].normal.dot(direction);
    const double needed = constraints[l].bound - constraints[l].normal.dot(point);  // along t >= needed
    if (std::abs(along) < 1e-12) {
      if (needed > kSatisfied) return false;  // parallel to the line and violated everywhere on it
      continue;
    }
    if (along > 0.0)
      lo = std::max(lo, needed / along);
    else
      hi = std::min(hi, needed / along);
  }
  if (lo > hi + kSatisfied) return false;
  const double t = std::clamp(direction.dot(target - point), lo, std::max(lo, hi));
  out = point + t * direction;
  return true;
}

// On the plane constraints[k].normal . x = constraints[k].bound: the x nearest `target` that meets
// constraints[l] for l < k.
bool solve_plane(std::size_t k, const Vec3& target, std::span<const HalfSpace> constraints, Vec3& out) {
  const Vec3& nk = constraints[k].normal;
  const double bk = constraints[k].bound;
  Vec3 x = target + (bk - nk.dot(target)) * nk;  // the target's projection onto the plane
  for (std::size_t l = 0; l < k; ++l) {
    const Vec3& nl = constraints[l].normal;
    const double bl = constraints[l].bound;
    if (nl.dot(x) >= bl - kSatisfied) continue;
    // The optimum now lies on the line where planes k and l meet.
    Vec3 direction = nk.cross(nl);
    const double sine = direction.norm();
    if (sine < 1e-9) return false;  // parallel planes: constraint l is violated all over plane k
    direction /= sine;
    const double cosine = nk.dot(nl), det = sine * sine;
    const Vec3 point = ((bk - cosine * bl) / det) * nk + ((bl - cosine * bk) / det) * nl;
    if (!solve_line(point, direction, target, constraints, l, x)) return false;
  }
  out = x;
  return true;
}

// The constraints that can bind: with every bound <= 0 the origin is feasible, so the optimum lies within
// |v - nominal| <= |nominal|, and a half-space that holds on that whole ball (normal . nominal - |nominal|
// >= bound) changes nothing. Copies the others to `out`; returns how many.
std::size_t binding_constraints(const Vec3& nominal, std::span<const HalfSpace> constraints, HalfSpace* out) {
  double worst = -std::numeric_limits<double>::infinity();
  for (const auto& h : constraints) worst = std::max(worst, h.bound);
  if (worst > 0.0) {
    std::copy(constraints.begin(), constraints.end(), out);
    return constraints.size();
  }
  const double speed = nominal.norm();
  std::size_t count = 0;
  for (const auto& h : constraints) {  // branch-free: write each, keep those that can bind
    out[count] = h;
    count += static_cast<std::size_t>(h.normal.dot(nominal) - speed < h.bound + kSatisfied);
  }
  // Those the nominal violates first: the incremental solve then rarely has to revisit a plane.
  std::size_t front = 0;
  for (std::size_t k = 0; k < count; ++k)
    if (out[k].normal.dot(nominal) < out[k].bound) std::swap(out[front++], out[k]);
  return count;
}

bool project_incremental(const Vec3& nominal, std::span<const HalfSpace> constraints, Vec3& out) {
  Vec3 v = nominal;
  for (std::size_t k = 0; k < constraints.size(); ++k) {
    if (constraints[k].normal.dot(v) >= constraints[k].bound - kSatisfied) continue;
    if (!solve_plane(k, nominal, constraints, v)) return false;
  }
  out = v;
  return true;
}

}  // namespace

// Hildreth's dual coordinate ascent (Hildreth, Naval Res. Logist. Q. 4, 1957) where the constraints cannot
// all hold (vehicles already inside the safety distance from several sides): converges for several
// constraints; after kSolverSweeps sweeps without convergence the iterate is pulled towards the origin
// until it meets every constraint (the origin is feasible when every bound is <= 0, i.e. no pair is already
// too close).
Vec3 project_velocity(const Vec3& nominal, std::span<const HalfSpace> all) {
  assert(all.size() <= kMaxConstraints);
  std::array<HalfSpace, kMaxConstraints> kept;
  const std::span<const HalfSpace> constraints(kept.data(), binding_constraints(nominal, all, kept.data()));
  Vec3 exact;
  if (project_incremental(nominal, constraints, exact)) return exact;
  std::array<double, kMaxConstraints> multiplier{};
  Vec3 v = nominal;
  for (int sweep = 0; sweep < kSolverSweeps; ++sweep) {
    double largest = 0.0;
    for (std::size_t k = 0; k < constraints.size(); ++k) {
      const double step = std::max(-multiplier[k], constraints[k].bound - constraints[k].normal.dot(v));
      multiplier[k] += step;
      v += step * constraints[k].normal;
      largest = std::max(largest, std::abs(step));
    }
    if (largest < kSolverTolerance) return v;
  }
  double t = 1.0;
  for (const auto& h : constraints) {
    const double along = h.normal.dot(v);
    if (h.bound <= 0.0 && along < h.bound) t = std::min(t, h.bound / along);
  }
  return t * v;
}

Vec3 detail::project_velocity(const Vec3& nominal, std::span<const Vec3> normals, std::span<const double> bounds) {
  assert(normals.size() == bounds.size() && normals.size() <= kMaxConstraints);
  std::array<HalfSpace, kMaxConstraints> constraints;
  for (std::size_t k = 0; k < normals.size(); ++k) constraints[k] = HalfSpace{normals[k], bounds[k]};
  return avoidance::project_velocity(nominal, std::span<const HalfSpace>(constraints.data(), normals.size()));
}

}  // namespace ef::avoidance
