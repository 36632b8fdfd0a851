// Layer 1, reciprocal passing, and the crowd handover (see passing.hpp and docs/avoidance.md).
#include "individual/avoidance/passing.hpp"

#include <algorithm>
#include <cmath>

namespace ef::avoidance {

namespace {
// 3 x^2 - 2 x^3 on [0, 1], and its derivatives.
double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}
double smoothstep_slope(double x) { return x <= 0.0 || x >= 1.0 ? 0.0 : 6.0 * x * (1.0 - x); }
double smoothstep_curvature(double x) { return x <= 0.0 || x >= 1.0 ? 0.0 : 6.0 - 12.0 * x; }

PassConflict pass_conflict(const AvoidanceConfig& c, int id_i, int id_j, const Vec3& qi, const Vec3& ui,
                           const Vec3& qj, const Vec3& uj) {
  PassConflict out;
  const Vec3 r = qj - qi;
  const double outer = c.pass_range + c.pass_brake_range;
  const double r2 = r.squaredNorm();
  if (r2 >= outer * outer) return out;  // beyond the braking range (no square root for the many far pairs)
  const Vec3 w = ui - uj;  // i's motion relative to j
  const double w2 = w.squaredNorm();
  if (w2 < 1e-6) return out;  // no relative motion: nothing to pass (the barrier still holds)
  // Closest point of approach of the references moving straight on: the miss vector from i to j,
  // |miss|^2 = r2 - (r.w)^2 / w2. The pairs that miss by pass_distance or more (most) are told apart
  // without a division or a square root.
  const double rw = r.dot(w);
  if (r2 * w2 - rw * rw >= c.pass_distance * c.pass_distance * w2) return out;
  out.distance = std::sqrt(r2);
  const double tau = rw / w2;
  const Vec3 miss = r - tau * w;
  // Shift away from where j will be; head-on (miss ~ 0) to the right of the relative motion, seen from
  // above. Both vehicles of a pair get opposite directions (miss, w and the id order all flip).
  const double sign = 2.0 * static_cast<double>(id_i < id_j) - 1.0;
  const Vec3 wh(w.x(), w.y(), 0.0);
  const Vec3 right = wh.norm() > 1e-9 ? Vec3(w.y(), -w.x(), 0.0) / wh.norm() : Vec3(sign, 0.0, 0.0);
  Vec3 base = -miss + 0.1 * c.pass_distance * right;
  base.normalize();
  if (c.vertical_share > 0.0) {
    base = (1.0 - c.vertical_share) * base + c.vertical_share * sign * Vec3::UnitZ();
    base.normalize();
  }
  out.direction = base;
  // r_new = r - 2 s e must clear pass_distance along e.
  out.shift = std::max(0.0, 0.5 * (c.pass_distance + miss.dot(base)));
  out.away = out.distance > 1e-12 ? Vec3(-r / out.distance) : Vec3(-base);
  out.active = out.shift > 0.0;
  return out;
}
}  // namespace

void pass_conflicts(const AvoidanceConfig& c, std::size_t i, std::span<const std::size_t> list,
                    const Neighbourhood& fleet, std::vector<PassConflict>& out) {
  const Setpoint& ri = fleet.references[i];
  for (const std::size_t j : list) {
    const Setpoint& rj = fleet.references[j];
    PassConflict pc = pass_conflict(c, fleet.ids[i], fleet.ids[j], ri.position, ri.velocity, rj.position, rj.velocity);
    if (!pc.active) continue;
    pc.neighbour = j;
    out.push_back(pc);
  }
}

// The pass is a manoeuvre between two vehicles. A vehicle with a second conflict in range has no
// minimum-deviation pass to make (the summed shifts cannot clear everyone, and braking every pair to
// pass_speed stalls a crowd), so its pairs fade out of layer 1 (no shift, no braking) as the
// second-strongest conflict comes in, and the barrier with its right-hand rule resolves the crowd. A pair
// acts with the smaller authority of its two vehicles, so both still treat it alike.
double pass_authority(const AvoidanceConfig& c, std::span<const PassConflict> conflicts) {
  double strongest = 0.0, second = 0.0;
  for (const auto& pc : conflicts) {
    const double presence = 1.0 - smoothstep((pc.distance - c.pass_range) / c.pass_brake_range);
    second = std::max(second, std::min(strongest, presence));
    strongest = std::max(strongest, presence);
  }
  return 1.0 - second;
}

// A pair in a passing manoeuvre slows so that its references approach (and then separate) at no more than
// 2 pass_speed within pass_range, braking to it over pass_brake_range: the shift, a function of their
// distance, then changes no faster than the vehicles can follow. Both vehicles of a pair scale their speed
// by the same factor.
double pass_speed_scale(const AvoidanceConfig& c, std::size_t i, std::span<const PassConflict> conflicts,
                        const Neighbourhood& fleet) {
  double scale = 1.0;
  for (const auto& pc : conflicts) {
    const std::size_t j = pc.neighbour;
    const double authority = std::min(fleet.authority[i], fleet.authority[j]);
    if (authority <= 0.0) continue;
    const double rate = std::abs(pc.away.dot(fleet.references[i].velocity - fleet.references[j].velocity));
    const double x = (pc.distance - c.pass_range) / c.pass_brake_range;
    const double limit = 2.0 * (c.pass_speed + (c.max_speed - c.pass_speed) * smoothstep(x));
    if (rate > limit) scale = std::min(scale, 1.0 - authority * (1.0 - limit / rate));
  }
  return scale;
}

// The shift of the reference, and its rate (for the velocity feed-forward) from the rate at which the
// pair's references approach or separate (chain rule through their distance).
PassShift pass_shift(const AvoidanceConfig& c, std::size_t i, const Vec3& reference_velocity,
                     std::span<const PassConflict> conflicts, const Neighbourhood& fleet) {
  PassShift out;
  for (const auto& pc : conflicts) {
    if (pc.distance >= c.pass_range) continue;
    const std::size_t j = pc.neighbour;
    // The authority counts as constant here: in a two-vehicle pass it is 1.
    const double authority = std::min(fleet.authority[i], fleet.authority[j]);
    if (authority <= 0.0) continue;
    const double span = c.pass_range - c.pass_full_range;
    const double x = (pc.distance - c.pass_full_range) / span;
    const double weight = 1.0 - smoothstep(x);
    // d|q_i - q_j|/dt with the slowed velocities (j's set-point is still its own: use its scale).
    const Vec3 uj = fleet.references[j].velocity * fleet.speed_scale[j];
    const double opening = pc.away.dot(reference_velocity - uj);
    const Vec3 shift = authority * pc.shift * pc.direction;
    out.offset += weight * shift;
    out.rate += -smoothstep_slope(x) / span * opening * shift;
    out.acceleration += -smoothstep_curvature(x) / (span * span) * opening * opening * shift;
  }
  const double length = out.offset.norm();
  if (length > c.max_pass_offset) {
    out.offset *= c.max_pass_offset / length;
    out.rate *= c.max_pass_offset / length;
    out.acceleration *= c.max_pass_offset / length;
  }
  return out;
}

}  // namespace ef::avoidance
