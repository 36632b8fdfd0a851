// eq. (7): circumradius of three waypoints and the velocity profile built on it.
#include "individual/following/velocity_profile.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

namespace ef::following {

namespace {
// Below this |ab x ac| relative to the side lengths, the points are treated as collinear.
constexpr double kCollinear = 1e-12;
}  // namespace

double circumradius(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, bc = c - b;
  const double area2 = ab.cross(ac).norm();  // twice the triangle's area
  const double product = ab.norm() * bc.norm() * ac.norm();
  if (!(area2 > kCollinear * std::max(product, 1e-300))) return std::numeric_limits<double>::infinity();
  return product / (2.0 * area2);
}

Vec3 circumcurvature(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double r = circumradius(a, b, c);
  if (!std::isfinite(r)) return Vec3::Zero();
  // Circumcentre in the triangle's plane (barycentric form with u = a - c, v = b - c):
  // centre = c + ((|u|^2 v - |v|^2 u) x (u x v)) / (2 |u x v|^2).
  const Vec3 u = a - c, v = b - c;
  const Vec3 w = u.cross(v);
  const Vec3 centre = c + (u.squaredNorm() * v - v.squaredNorm() * u).cross(w) / (2.0 * w.squaredNorm());
  const Vec3 to_centre = centre - b;
  const double n = to_centre.norm();
  assert(n > 0.0);
  return to_centre / (n * r);
}

double velocity_profile(double radius, const ProfileConfig& config) {
  assert(!std::isnan(radius) && radius > 0.0);
  const double inverse = std::isinf(radius) ? 0.0 : 1.0 / radius;  // r = inf on straight lines
  return config.min_speed +
         std::max(0.0, (config.max_speed - config.min_speed) - config.curvature_gain * inverse);
}

}  // namespace ef::following
