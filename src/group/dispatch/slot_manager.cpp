// Slots that keep the separation from every claimed one; see slot_manager.hpp.
#include "group/dispatch/slot_manager.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "group/dispatch/slots.hpp"

namespace ef::dispatch {

namespace {

// Claims are compared with a hair of tolerance, so that two slots placed exactly one separation apart
// (the ring's own chord) are not refused for rounding.
constexpr double kTolerance = 1e-9;

bool clear_of(const Vec3& p, const std::vector<Vec3>& points, double separation) {
  return std::all_of(points.begin(), points.end(),
                     [&](const Vec3& q) { return (p - q).norm() >= separation - kTolerance; });
}

}  // namespace

bool slots_keep_separation(const Grid& grid, const std::vector<Vec3>& slots, double separation,
                           const std::vector<Vec3>& claimed) {
  for (std::size_t i = 0; i < slots.size(); ++i) {
    if (!free_point(grid, slots[i]) || !clear_of(slots[i], claimed, separation)) return false;
    for (std::size_t j = i + 1; j < slots.size(); ++j)
      if ((slots[i] - slots[j]).norm() < separation - kTolerance) return false;
  }
  return true;
}

std::vector<Vec3> place_slots(const Grid& grid, const Vec3& centre, int uavs, double separation,
                              const std::vector<Vec3>& claimed) {
  if (uavs < 1) return {};
  const double r = slot_radius(uavs, separation);
  // 1. The ring, turned in steps of 1/36 of the slot spacing, then widened 10 % at a time up to one
  //    separation more (without claims nearby this is the plain ring of event_slots()).
  if (grid.dims() == 1) {
    // In a 1-D domain the slots line up along x, shifted by up to one separation.
    for (int shift = 0; shift <= 16; ++shift)
      for (int sign : {1, -1}) {
        std::vector<Vec3> line;
        for (int k = 0; k < uavs; ++k) {
          Vec3 p = centre;
          p[0] += separation * (k - 0.5 * (uavs - 1)) + sign * separation * shift / 16.0;
          line.push_back(p);
        }
        if (slots_keep_separation(grid, line, separation, claimed)) return line;
        if (shift == 0) break;
      }
    return {};
  }
  if (uavs == 1) {
    if (slots_keep_separation(grid, {centre}, separation, claimed)) return {centre};
  } else {
    const double spacing = 2.0 * std::numbers::pi / uavs;
    const double widest = 1.0 + separation / r;
    std::vector<double> scales;
    for (double scale = 1.0; scale < widest; scale *= 1.1) scales.push_back(scale);
    scales.push_back(widest);
    for (double scale : scales)
      for (int turn = 0; turn < 36; ++turn) {
        auto slots = event_slots(centre, uavs, separation * scale, spacing * turn / 36.0);
        if (slots_keep_separation(grid, slots, separation, claimed)) return slots;
      }
  }
  // 2. Each slot on its own: the nearest point to its ring place, within one separation of the ring,
  //    that is free and clear of the claims and of the slots placed before it; the ring places turned
  //    in 36 steps, the first turn that places every slot wins.
  constexpr int kRadii = 17, kAngles = 144;
  std::vector<Vec3> candidates;
  const double inner = std::max(0.0, r - separation), outer = r + separation;
  for (int i = 0; i < kRadii; ++i) {
    const double rho = inner + (outer - inner) * i / (kRadii - 1);
    const int angles = rho == 0.0 ? 1 : kAngles;
    for (int a = 0; a < angles; ++a) {
      Vec3 p = centre;
      p[0] += rho * std::cos(2.0 * std::numbers::pi * a / angles);
      p[1] += rho * std::sin(2.0 * std::numbers::pi * a / angles);
      if (free_point(grid, p) && clear_of(p, claimed, separation)) candidates.push_back(p);
    }
  }
  if (static_cast<int>(candidates.size()) < uavs) return {};
  const double spacing = 2.0 * std::numbers::pi / uavs;
  for (int turn = 0; turn < 36; ++turn) {
    const auto anchors = event_slots(centre, uavs, separation, spacing * turn / 36.0);
    std::vector<Vec3> placed;
    for (const Vec3& anchor : anchors) {
      const Vec3* best = nullptr;
      double best_d = 0.0;
      for (const Vec3& c : candidates) {
        if (!clear_of(c, placed, separation)) continue;
        const double d = (c - anchor).squaredNorm();
        if (!best || d < best_d) {
          best = &c;
          best_d = d;
        }
      }
      if (!best) break;
      placed.push_back(*best);
    }
    if (static_cast<int>(placed.size()) == uavs) return placed;
  }
  return {};
}

}  // namespace ef::dispatch
