// Reciprocal passing and barrier-function safety filter (see safety_filter.hpp and docs/avoidance.md).
#include "individual/avoidance/safety_filter.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>

#include <limits>

namespace ef {

namespace {
constexpr int kMaxConstraints = 16;  // nearest neighbours considered per vehicle
constexpr int kSolverSweeps = 60;          // Hildreth sweeps at most (a few constraints converge in a few)
constexpr double kSolverTolerance = 1e-7;  // m/s
constexpr double kChanged = 1e-12;

struct HalfSpace {
  Vec3 normal;   // unit
  double bound;  // normal . v >= bound
};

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

// The same problem by Hildreth's dual coordinate ascent (Hildreth, Naval Res. Logist. Q. 4, 1957) where the
// constraints cannot all hold (vehicles already inside the safety distance from several sides): converges for several constraints; after kSolverSweeps sweeps without
// convergence the iterate is pulled towards the origin until it meets every constraint (the origin is
// feasible when every bound is <= 0, i.e. no pair is already too close).
Vec3 project(const Vec3& nominal, std::span<const HalfSpace> all) {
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

// 3 x^2 - 2 x^3 on [0, 1], and its derivative.
double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}
double smoothstep_slope(double x) { return x <= 0.0 || x >= 1.0 ? 0.0 : 6.0 * x * (1.0 - x); }
double smoothstep_curvature(double x) { return x <= 0.0 || x >= 1.0 ? 0.0 : 6.0 - 12.0 * x; }

using detail::PassConflict;

PassConflict pass_conflict(const AvoidanceConfig& c, std::size_t i, std::size_t j, const Vec3& qi, const Vec3& ui,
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
  // above. Both vehicles of a pair get opposite directions (miss, w and the index order all flip).
  const double sign = 2.0 * static_cast<double>(i < j) - 1.0;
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

Vec3 detail::project_velocity(const Vec3& nominal, std::span<const Vec3> normals, std::span<const double> bounds) {
  assert(normals.size() == bounds.size() && normals.size() <= static_cast<std::size_t>(kMaxConstraints));
  std::array<HalfSpace, kMaxConstraints> constraints;
  for (std::size_t k = 0; k < normals.size(); ++k) constraints[k] = HalfSpace{normals[k], bounds[k]};
  return project(nominal, std::span<const HalfSpace>(constraints.data(), normals.size()));
}

AvoidanceConfig avoidance_config(const VehicleConfig& vehicle) {
  AvoidanceConfig config;
  config.separation = vehicle.separation;
  config.max_speed = vehicle.max_speed;
  config.pass_distance = vehicle.separation + config.margin + 0.04;
  config.pass_range = 2.0 * vehicle.separation;
  config.pass_full_range = 0.6 * vehicle.separation;
  config.max_pass_offset = 0.5 * vehicle.separation + 0.03;
  config.pass_speed = std::min(vehicle.min_speed, vehicle.max_speed);
  config.right_hand_range = 2.0 * vehicle.separation;
  return config;
}

SafetyFilter::SafetyFilter(AvoidanceConfig config) : config_(config) {
  assert(config_.separation > 0.0 && config_.margin >= 0.0 && config_.barrier_gain > 0.0);
  assert(config_.max_speed > 0.0 && config_.right_hand_range >= 0.0);
  assert(config_.pass_distance <= 0.0 ||
         (config_.pass_range > config_.pass_full_range && config_.pass_full_range >= 0.0 &&
          config_.pass_speed > 0.0 && config_.pass_brake_range > 0.0 && config_.max_pass_offset >= 0.0));
  assert(config_.vertical_share >= 0.0 && config_.vertical_share < 1.0);
}

void SafetyFilter::filter(std::span<const VehicleState> states, std::span<Setpoint> setpoints,
                          std::span<const std::uint8_t> passive) {
  assert(states.size() == setpoints.size());
  assert(passive.empty() || passive.size() == states.size());
  const auto is_passive = [&](std::size_t k) { return !passive.empty() && passive[k] != 0; };
  const std::size_t n = states.size();
  modified_ = 0;
  constrained_ = 0;
  offset_.assign(n, Vec3::Zero());
  speed_scale_.assign(n, 1.0);
  if (n < 2) return;
  const AvoidanceConfig& c = config_;
  const double safety = safety_distance();
  const double gamma = c.barrier_gain;
  const bool passing = c.pass_distance > 0.0;
  positions_.resize(n);
  nominal_.resize(n);
  references_.assign(setpoints.begin(), setpoints.end());  // layer 1 reads them while they change
  double fastest = 0.0, farthest_reference = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    positions_[i] = states[i].position;
    assert(positions_[i].allFinite());
    assert(setpoints[i].position.allFinite() && setpoints[i].velocity.allFinite());
    // The velocity the position loop will command for this set-point.
    const Vec3 v = setpoints[i].velocity + c.position_gain * (setpoints[i].position - states[i].position);
    nominal_[i] = v;
    fastest = std::max(fastest, v.norm());
    farthest_reference = std::max(farthest_reference, (setpoints[i].position - states[i].position).norm());
  }
  // A passive vehicle's own motion adds to the closing speed that its neighbours answer for.
  double fastest_passive = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    if (is_passive(i)) fastest_passive = std::max(fastest_passive, states[i].velocity.norm());
  // A neighbour farther than this cannot make the barrier bind: gamma h / 2 exceeds any closing speed.
  double reach = std::max(safety + (2.0 * fastest + fastest_passive) / gamma, c.right_hand_range);
  // References within the passing ranges, whatever the vehicles' distance from their references.
  if (passing) reach = std::max(reach, c.pass_range + c.pass_brake_range + 2.0 * farthest_reference);
  grid_.build(positions_, reach);
  neighbours_.clear();
  if (candidates_.size() < n) candidates_.resize(n);  // room for every vehicle: the grid writes unchecked
  neighbour_begin_.resize(n);
  neighbour_end_.resize(n);
  // In cell order, so that the vehicles of one cell share the grid's column look-ups.
  for (const auto& entry : grid_.order()) {
    const std::size_t i = entry.second;
    neighbour_begin_[i] = neighbours_.size();
    std::size_t found = grid_.neighbours_by_distance(i, reach, candidates_.data());
    // A crowd keeps its closest kMaxConstraints (by distance, ties by index: a unique set). Their order
    // does not matter (the projection is exact, layer 1 sums), so they are selected, not sorted: the
    // squared radius that holds at least kMaxConstraints is narrowed by counting (halving, then
    // bisection; branch-free passes that pipeline, unlike a selection's unpredictable branches), the
    // candidates beyond it are dropped, and the few left over (equal up to the bisection's resolution)
    // go one at a time, the farthest first.
    constexpr auto kKeep = static_cast<std::size_t>(kMaxConstraints);
    if (found > kKeep) {
      const auto count_within = [&](double limit2) {
        std::size_t inside = 0;
        for (std::size_t e = 0; e < found; ++e) inside += static_cast<std::size_t>(candidates_[e].first <= limit2);
        return inside;
      };
      double hi = reach * reach, lo = 0.0;  // count_within(hi) >= kKeep
      for (double limit2 = 0.5 * hi; limit2 > 1e-12; limit2 *= 0.5) {
        if (count_within(limit2) < kKeep) {
          lo = limit2;
          break;
        }
        hi = limit2;
      }
      for (int round = 0; round < 6; ++round) {
        const double mid = 0.5 * (lo + hi);
        (count_within(mid) >= kKeep ? hi : lo) = mid;
      }
      std::size_t kept = 0;
      for (std::size_t e = 0; e < found; ++e) {
        candidates_[kept] = candidates_[e];
        kept += static_cast<std::size_t>(candidates_[e].first <= hi);
      }
      found = kept;
      for (; found > kKeep; --found) {
        std::size_t farthest = 0;
        for (std::size_t e = 1; e < found; ++e) {
          const auto& a = candidates_[farthest];
          const auto& b = candidates_[e];
          if (a.first < b.first || (a.first == b.first && a.second < b.second)) farthest = e;
        }
        candidates_[farthest] = candidates_[found - 1];
      }
    }
    const auto keep = candidates_.begin() + static_cast<std::ptrdiff_t>(found);
    for (auto it = candidates_.begin(); it != keep; ++it) neighbours_.push_back(it->second);
    neighbour_end_[i] = neighbours_.size();
  }
  auto list = [&](std::size_t i) {
    return std::span<const std::size_t>(neighbours_.data() + neighbour_begin_[i],
                                        neighbour_end_[i] - neighbour_begin_[i]);
  };

  // Layer 1a: a pair in a passing manoeuvre slows so that its references approach (and then separate)
  // at no more than 2 pass_speed within pass_range, braking to it over pass_brake_range: the shift, a
  // function of their distance, then changes no faster than the vehicles can follow. Both vehicles of a
  // pair scale their speed by the same factor.
  // Crowd handover: the pass is a manoeuvre between two vehicles. A vehicle with a second conflict in
  // range has no minimum-deviation pass to make (the summed shifts cannot clear everyone), so its pairs
  // fade out of layer 1 (no shift, no braking) as the second-strongest conflict comes in, and the
  // barrier with its right-hand rule resolves the crowd. authority_[i] = 1 - (presence of i's
  // second-strongest conflict), presence = 1 within pass_range, 0 beyond the braking range; a pair acts
  // with the smaller authority of its two vehicles, so both still treat it alike.
  // Only the active conflicts are kept (compactly, per vehicle): the later loops visit just those.
  pass_.clear();
  pass_begin_.assign(n + 1, 0);
  authority_.assign(n, 1.0);
  if (passing) {
    for (std::size_t i = 0; i < n; ++i) {
      double strongest = 0.0, second = 0.0;
      pass_begin_[i] = pass_.size();
      for (std::size_t k = neighbour_begin_[i]; k < neighbour_end_[i]; ++k) {
        const std::size_t j = neighbours_[k];
        const PassConflict pc = pass_conflict(c, i, j, references_[i].position, references_[i].velocity,
                                              references_[j].position, references_[j].velocity);
        if (!pc.active) continue;
        pass_.push_back({j, pc});
        const double presence = 1.0 - smoothstep((pc.distance - c.pass_range) / c.pass_brake_range);
        second = std::max(second, std::min(strongest, presence));
        strongest = std::max(strongest, presence);
      }
      authority_[i] = 1.0 - second;
    }
    pass_begin_[n] = pass_.size();
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t k = pass_begin_[i]; k < pass_begin_[i + 1]; ++k) {
        const auto& [j, pc] = pass_[k];
        const double authority = std::min(authority_[i], authority_[j]);
        if (authority <= 0.0) continue;
        const double rate = std::abs(pc.away.dot(references_[i].velocity - references_[j].velocity));
        const double x = (pc.distance - c.pass_range) / c.pass_brake_range;
        const double limit = 2.0 * (c.pass_speed + (c.max_speed - c.pass_speed) * smoothstep(x));
        if (rate > limit)
          speed_scale_[i] = std::min(speed_scale_[i], 1.0 - authority * (1.0 - limit / rate));
      }
    }
  }

  std::array<HalfSpace, kMaxConstraints> constraints;
  std::array<std::size_t, kMaxConstraints> constraint_neighbour{};  // the j of constraints[k]
  std::array<double, kMaxConstraints> constraint_distance{};        // and |p_i - p_j|
  for (std::size_t i = 0; i < n; ++i) {
    if (is_passive(i)) continue;  // it ignores its set-point: nothing to change
    const Setpoint& original = references_[i];
    const double scale = speed_scale_[i];
    Vec3 reference_velocity = original.velocity * scale;
    Vec3 acceleration = original.acceleration * (scale * scale);  // centripetal: v^2 / r
    // Layer 1b: the shift of the reference, and its rate (for the velocity feed-forward) from the rate at
    // which the pair's references approach or separate.
    Vec3 offset = Vec3::Zero(), offset_rate = Vec3::Zero(), offset_acceleration = Vec3::Zero();
    if (passing) {
      for (std::size_t k = pass_begin_[i]; k < pass_begin_[i + 1]; ++k) {
        const auto& [j, pc] = pass_[k];  // layer 1a's, for the same references
        if (pc.distance >= c.pass_range) continue;
        // The authority counts as constant here: in a two-vehicle pass it is 1.
        const double authority = std::min(authority_[i], authority_[j]);
        if (authority <= 0.0) continue;
        const double span = c.pass_range - c.pass_full_range;
        const double x = (pc.distance - c.pass_full_range) / span;
        const double weight = 1.0 - smoothstep(x);
        // d|q_i - q_j|/dt with the slowed velocities (j's set-point is still its own: use its scale).
        const Vec3 uj = references_[j].velocity * speed_scale_[j];
        const double opening = pc.away.dot(reference_velocity - uj);
        const Vec3 shift = authority * pc.shift * pc.direction;
        offset += weight * shift;
        offset_rate += -smoothstep_slope(x) / span * opening * shift;
        offset_acceleration += -smoothstep_curvature(x) / (span * span) * opening * opening * shift;
      }
      const double length = offset.norm();
      if (length > c.max_pass_offset) {
        offset *= c.max_pass_offset / length;
        offset_rate *= c.max_pass_offset / length;
        offset_acceleration *= c.max_pass_offset / length;
      }
    }
    offset_[i] = offset;
    const Vec3 desired_reference = original.position + offset;
    const Vec3 desired_feed = reference_velocity + offset_rate;
    Vec3 desired = desired_feed + c.position_gain * (desired_reference - states[i].position);
    const Vec3 wanted = desired;

    // Layer 2: the barrier.
    std::size_t count = 0;
    double blocking = 0.0;
    const double right_hand_angle =
        c.right_hand_angle <= 0.0 ? 0.0
        : passing ? c.pass_right_hand_angle + (c.right_hand_angle - c.pass_right_hand_angle) * (1.0 - authority_[i])
                : c.right_hand_angle;
    const double desired_speed = desired.norm();
    // Beyond this distance 0.5 gamma h > 2 |desired| (below): the pair cannot bind.
    const double binding = safety + 4.0 * desired_speed / gamma + 1e-6;
    // Right-hand rule factors (zero where the rule is off).
    const double wanted_speed = wanted.norm();
    const bool right_hand = right_hand_angle > 0.0 && wanted_speed > 1e-9 && c.right_hand_range > safety;
    const double proximity_scale = right_hand ? 1.0 / (c.right_hand_range - safety) : 0.0;
    const double inverse_speed = right_hand ? 1.0 / wanted_speed : 0.0;
    for (std::size_t j : list(i)) {
      Vec3 away = positions_[i] - positions_[j];
      const double distance2 = away.squaredNorm();
      const bool alone = is_passive(j);  // i answers for the whole of dh/dt
      if (!alone && distance2 > binding * binding) continue;
      double distance = std::sqrt(distance2);
      if (distance < 1e-9) {
        // Coincident vehicles: split them along x, the lower index to -x (deterministic, no NaN).
        away = Vec3(i < j ? -1.0 : 1.0, 0.0, 0.0);
        distance = 0.0;
      } else {
        away *= 1.0 / distance;
      }
      const double h = distance - safety;  // barrier h_ij = |p_i - p_j| - D_s
      // With every bound <= 0 the origin is feasible, so the projection moves `desired` by at most its
      // length: a half-space that holds for every |v| <= 2 |desired| cannot bind.
      if (!alone && 0.5 * gamma * h > 2.0 * desired_speed + 1e-9) continue;
      // dh/dt = away . (v_i - v_j) >= -gamma h, shared between the two: i answers for half of it, given
      // j's measured motion (a neighbour moving out of the way lets a queue move on). Against a passive
      // j, i answers for all of it, j's motion towards i included.
      // The credit shrinks with how much j means to slow down: its commanded speed over its measured
      // one (a neighbour braking to a stop gives none; one that keeps its speed gives all of it).
      const double measured_j = states[j].velocity.norm();
      const double intent = measured_j > 1e-9 ? std::min(1.0, nominal_[j].norm() / measured_j) : 1.0;
      const double neighbour = std::min(0.0, away.dot(states[j].velocity)) * intent;
      const double bound = alone ? -gamma * h + away.dot(states[j].velocity) : -0.5 * gamma * h + neighbour;
      if (bound < -2.0 * desired_speed - 1e-9) continue;  // the same argument
      constraint_neighbour[count] = j;
      constraint_distance[count] = distance;
      constraints[count++] = {away, bound};
      // Right-hand rule: how strongly j blocks the way ahead (1 at the safety distance, straight ahead;
      // 0 beyond right_hand_range or when not closing in). Branch-free: it runs for every constraint.
      const double proximity = std::clamp((c.right_hand_range - distance) * proximity_scale, 0.0, 1.0);
      blocking = std::max(blocking, proximity * std::max(0.0, -away.dot(wanted)) * inverse_speed);
    }
    if (blocking > 0.0) {
      // Turn the wanted velocity to the right (clockwise seen from above, z up).
      const double angle = -right_hand_angle * blocking;
      const double cs = std::cos(angle), sn = std::sin(angle);
      desired = Vec3(cs * desired.x() - sn * desired.y(), sn * desired.x() + cs * desired.y(), desired.z());
    }
    Vec3 safe = project(desired, std::span<const HalfSpace>(constraints.data(), count));
    // Vertical way out of a jam: a vehicle that the barrier holds to less than half the progress it wants
    // climbs or descends, by index order against the neighbours that hold it (the lower index climbs), so
    // that a symmetric crowd, where every horizontal way is shut, passes over and under itself.
    const double wanted_speed2 = desired.squaredNorm();
    if (c.unblock_climb_speed > 0.0 && wanted_speed2 > 1e-4) {
      const double progress = safe.dot(desired) / wanted_speed2;
      if (progress < 0.5) {
        double order = 0.0;
        for (std::size_t k = 0; k < count; ++k) {
          const std::size_t j = constraint_neighbour[k];
          if (constraints[k].normal.dot(desired) < 0.0 && constraint_distance[k] < safety + c.margin + 0.1)
            order += i < j ? 1.0 : -1.0;
        }
        if (order != 0.0) {
          const double stuck = std::min(1.0, (0.5 - progress) / 0.5);
          desired.z() += std::copysign(stuck * c.unblock_climb_speed, order);
          safe = project(desired, std::span<const HalfSpace>(constraints.data(), count));
        }
      }
    }
    if ((safe - wanted).norm() > kChanged) {
      // Scaling towards zero keeps every constraint with bound <= 0 satisfied.
      if (safe.norm() > c.max_speed) safe *= c.max_speed / safe.norm();
      assert(safe.allFinite());
      setpoints[i].position = states[i].position;
      setpoints[i].velocity = safe;
      setpoints[i].acceleration = Vec3::Zero();
      ++constrained_;
      ++modified_;
    } else if (scale < 1.0 || offset.squaredNorm() > 0.0) {
      assert(desired_reference.allFinite() && desired_feed.allFinite() && offset_acceleration.allFinite());
      setpoints[i].position = desired_reference;
      setpoints[i].velocity = desired_feed;
      setpoints[i].acceleration = acceleration + offset_acceleration;
      ++modified_;
    }
  }
}

}  // namespace ef
