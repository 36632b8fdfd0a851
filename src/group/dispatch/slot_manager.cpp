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

bool slots_keep_separation(const FreeSpace& space, const std::vector<Vec3>& slots, double separation,
                           const std::vector<Vec3>& claimed) {
  for (std::size_t i = 0; i < slots.size(); ++i) {
    if (!space.clear(slots[i]) || !clear_of(slots[i], claimed, separation)) return false;
    for (std::size_t j = i + 1; j < slots.size(); ++j)
      if ((slots[i] - slots[j]).norm() < separation - kTolerance) return false;
  }
  return true;
}

namespace {

// The ring's slots keep `separation` from each other (its chord) and `spacing` from the claims.
bool ring_fits(const FreeSpace& space, const std::vector<Vec3>& slots, double separation, double spacing,
               const std::vector<Vec3>& claimed) {
  for (std::size_t i = 0; i < slots.size(); ++i) {
    if (!space.clear(slots[i]) || !clear_of(slots[i], claimed, spacing)) return false;
    for (std::size_t j = i + 1; j < slots.size(); ++j)
      if ((slots[i] - slots[j]).norm() < separation - kTolerance) return false;
  }
  return true;
}

// Step 2's candidates: a polar lattice within one separation of the ring, clear and `spacing` from the claims.
// `ring`: the spacing of the ring the lattice is about (0: separation).
std::vector<Vec3> lattice(const FreeSpace& space, const Vec3& centre, int uavs, double separation, double spacing,
                          const std::vector<Vec3>& claimed, double ring = 0.0) {
  constexpr int kRadii = 17, kAngles = 144;
  const double r = slot_radius(uavs, ring > 0.0 ? ring : separation);
  std::vector<Vec3> candidates;
  const double inner = std::max(0.0, r - separation), outer = r + separation;
  for (int i = 0; i < kRadii; ++i) {
    const double rho = inner + (outer - inner) * i / (kRadii - 1);
    const int angles = rho == 0.0 ? 1 : kAngles;
    for (int a = 0; a < angles; ++a) {
      Vec3 p = centre;
      p[0] += rho * std::cos(2.0 * std::numbers::pi * a / angles);
      p[1] += rho * std::sin(2.0 * std::numbers::pi * a / angles);
      if (space.clear(p) && clear_of(p, claimed, spacing)) candidates.push_back(p);
    }
  }
  return candidates;
}

// The ring and where its UAVs come to rest: a ring whose chord is below `spacing` spreads, as its UAVs'
// avoidance keeps spacing between them, to the same ring scaled to that chord (within the arrival radius of
// the slots for the usual margins). Both must fit, so that the spread is not pressed against a wall or a claim.
bool ring_rests(const FreeSpace& space, const Vec3& centre, const std::vector<Vec3>& slots, double chord,
                double separation, double spacing, const std::vector<Vec3>& claimed) {
  if (!ring_fits(space, slots, separation, spacing, claimed)) return false;
  if (slots.size() < 2 || chord >= spacing) return true;
  std::vector<Vec3> rest = slots;
  for (Vec3& p : rest) p = centre + (p - centre) * (spacing / chord);
  return ring_fits(space, rest, separation, spacing, claimed);
}

}  // namespace

std::optional<Vec3> replace_slot(const FreeSpace& space, const Vec3& centre, int uavs, double separation,
                                 const std::vector<Vec3>& claimed, double spacing, const Vec3& near, double ring) {
  spacing = std::max(spacing, separation);
  if (space.dims() == 1) {
    for (int k = 0; k <= 64; ++k)
      for (int sign : {1, -1}) {
        Vec3 p = near;
        p[0] += sign * separation * k / 32.0;
        if (std::abs(p[0] - centre[0]) <= separation * (0.5 * uavs + 1.0) && space.clear(p) &&
            clear_of(p, claimed, spacing))
          return p;
      }
    return std::nullopt;
  }
  const auto candidates = lattice(space, centre, uavs, separation, spacing, claimed, ring);
  const Vec3* best = nullptr;
  for (const Vec3& c : candidates)
    if (!best || (c - near).squaredNorm() < (*best - near).squaredNorm()) best = &c;
  return best ? std::optional<Vec3>(*best) : std::nullopt;
}

std::vector<Vec3> place_slots(const FreeSpace& space, const Vec3& centre, int uavs, double separation,
                              const std::vector<Vec3>& claimed, double spacing) {
  if (uavs < 1) return {};
  spacing = std::max(spacing, separation);
  const int dims = space.dims();
  const double r = slot_radius(uavs, separation);
  // 1. The ring, turned in steps of 1/36 of the slot spacing, then widened 10 % at a time up to one
  //    separation more (without claims nearby this is the plain ring of event_slots()).
  if (dims == 1) {
    // In a 1-D domain the slots line up along x, shifted by up to one separation.
    for (int shift = 0; shift <= 16; ++shift)
      for (int sign : {1, -1}) {
        std::vector<Vec3> line;
        for (int k = 0; k < uavs; ++k) {
          Vec3 p = centre;
          p[0] += separation * (k - 0.5 * (uavs - 1)) + sign * separation * shift / 16.0;
          line.push_back(p);
        }
        if (ring_rests(space, centre, line, separation, separation, spacing, claimed)) return line;
        if (shift == 0) break;
      }
    return {};
  }
  if (uavs == 1) {
    if (ring_fits(space, {centre}, separation, spacing, claimed)) return {centre};
  } else {
    const double angle_step = 2.0 * std::numbers::pi / uavs;
    const double widest = 1.0 + separation / r;
    std::vector<double> scales;
    for (double scale = 1.0; scale < widest; scale *= 1.1) scales.push_back(scale);
    scales.push_back(widest);
    for (double scale : scales)
      for (int turn = 0; turn < 36; ++turn) {
        auto slots = event_slots(centre, uavs, separation * scale, angle_step * turn / 36.0);
        const double chord = slots.size() < 2 ? spacing : (slots[0] - slots[1]).norm();
        if (ring_rests(space, centre, slots, chord, separation, spacing, claimed)) return slots;
      }
  }
  // 2. Each slot on its own: the nearest point to its ring place, within one separation of the ring,
  //    that is free and clear of the claims and of the slots placed before it; the ring places turned
  //    in 36 steps, the first turn that places every slot wins.
  const auto candidates = lattice(space, centre, uavs, separation, spacing, claimed);
  if (static_cast<int>(candidates.size()) < uavs) return {};
  const double angle_step = 2.0 * std::numbers::pi / uavs;
  for (int turn = 0; turn < 36; ++turn) {
    const auto anchors = event_slots(centre, uavs, separation, angle_step * turn / 36.0);
    std::vector<Vec3> placed;
    for (const Vec3& anchor : anchors) {
      const Vec3* best = nullptr;
      double best_d = 0.0;
      for (const Vec3& c : candidates) {
        if (!clear_of(c, placed, spacing)) continue;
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

std::vector<Vec3> place_slots(const Grid& grid, const Vec3& centre, int uavs, double separation,
                              const std::vector<Vec3>& claimed) {
  return place_slots(FreeSpace(grid, {}, 0.0), centre, uavs, separation, claimed);
}

bool slots_keep_separation(const Grid& grid, const std::vector<Vec3>& slots, double separation,
                           const std::vector<Vec3>& claimed) {
  return slots_keep_separation(FreeSpace(grid, {}, 0.0), slots, separation, claimed);
}

}  // namespace ef::dispatch
