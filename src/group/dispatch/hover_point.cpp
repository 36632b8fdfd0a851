// Where a UAV holds at its slot; see hover_point.hpp.
#include "group/dispatch/hover_point.hpp"

#include <algorithm>
#include <cmath>

namespace ef::dispatch {

Vec3 hover_point(const FreeSpace& space, const Vec3& centre, const Vec3& slot, const std::vector<Vec3>& others,
                 double offset, double keep, double wall_room) {
  Vec3 out = slot - centre;
  out[2] = 0.0;
  const double r = out.norm();
  if (!(offset > 0.0) || r < 1e-9) return slot;
  out /= r;
  for (const double f : {1.0, 0.5}) {
    const Vec3 p = slot + f * offset * out;
    if (space.bounded() && !(space.wall_distance(p, wall_room) >= wall_room)) continue;
    const bool fits = std::all_of(others.begin(), others.end(), [&](const Vec3& q) {
      const double now = (slot - q).head<2>().norm();
      if (now < 1e-12) return true;  // the slot itself
      return (p - q).head<2>().norm() >= std::min(now, keep);
    });
    if (fits) return p;
  }
  return slot;
}

bool holds_outside(const Vec3& centre, const std::vector<Vec3>& slots, const std::vector<Vec3>& claims, double reach) {
  if (slots.size() < 2) return false;
  const double r = (slots[0] - centre).head<2>().norm();
  const bool ring = std::all_of(slots.begin(), slots.end(),
                                [&](const Vec3& s) { return std::abs((s - centre).head<2>().norm() - r) <= 1e-9 * (1.0 + r); });
  return ring && on_its_own(centre, slots, claims, reach);
}

bool on_its_own(const Vec3& centre, const std::vector<Vec3>& slots, const std::vector<Vec3>& claims, double reach) {
  return std::none_of(claims.begin(), claims.end(), [&](const Vec3& q) {
    const bool own = std::any_of(slots.begin(), slots.end(), [&](const Vec3& s) { return (s - q).head<2>().norm() < 1e-12; });
    return !own && (q - centre).head<2>().norm() < reach;
  });
}

}  // namespace ef::dispatch
