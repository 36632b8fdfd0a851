// Layer 2, the barrier, and its deadlock breakers (see barrier.hpp and docs/avoidance.md).
#include "individual/avoidance/barrier.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cmath>
#include <limits>
#include <vector>

#include "individual/avoidance/velocity_projection.hpp"

namespace ef::avoidance {

namespace {
// Pairs whose direction is at least this steep (its z component) get the vertical share (below).
constexpr double kStacked = 0.3;
// The vertical approach speed the vertical share always allows (m/s).
constexpr double kSlowVertical = 0.3;
// The measured horizontal closing speed (m/s) at which the vertical share's slow approach is gone (below).
constexpr double kClosingHorizontal = 0.1;
// Below this speed (m/s), commanded and measured, a neighbour holds still (below).
constexpr double kHold = 0.05;

// True when v meets every half-space (to the projection's own tolerance).
bool meets(const Vec3& v, std::span<const HalfSpace> constraints) {
  return std::all_of(constraints.begin(), constraints.end(),
                     [&](const HalfSpace& h) { return h.normal.dot(v) >= h.bound - 1e-7; });
}
}  // namespace

Vec3 barrier_velocity(const AvoidanceConfig& c, std::size_t i, std::span<const std::size_t> list,
                      const Neighbourhood& fleet, const Vec3& wanted) {
  const double safety = c.safety_distance();
  const double gamma = c.barrier_gain;
  std::array<HalfSpace, kMaxConstraints> constraints;
  std::array<int, kMaxConstraints> constraint_neighbour{};   // the id of constraints[k]'s neighbour
  std::array<double, kMaxConstraints> constraint_distance{};  // and |p_i - p_j|
  std::array<std::uint8_t, kMaxConstraints> vertical_share{};  // 1: the vertical share of the pair before it
  std::size_t count = 0;
  double blocking = 0.0;
  const double right_hand_angle =
      c.right_hand_angle <= 0.0 ? 0.0
      : c.passing()             ? c.pass_right_hand_angle +
                                      (c.right_hand_angle - c.pass_right_hand_angle) * (1.0 - fleet.authority[i])
                                : c.right_hand_angle;
  const double desired_speed = wanted.norm();
  // Right-hand rule factors (zero where the rule is off).
  const double wanted_speed = wanted.norm();
  const bool right_hand = right_hand_angle > 0.0 && wanted_speed > 1e-9 && c.right_hand_range > safety;
  const double proximity_scale = right_hand ? 1.0 / (c.right_hand_range - safety) : 0.0;
  const double inverse_speed = right_hand ? 1.0 / wanted_speed : 0.0;
  const int id = fleet.ids[i];
  Vec3 desired = wanted;
  Vec3 safe = Vec3::Zero();
  std::size_t neighbour_count = 0;
  // Pairs that cannot bind are left out: a half-space that holds for every |v| <= 2 prune_speed cannot
  // change a projection that moves `desired` by at most its length, which holds while every bound is
  // <= 0. A neighbour already inside the safety distance (a positive bound) can push i much farther, onto
  // a neighbour left out; so where the projection comes out faster than 2 |desired|, the constraints are
  // built again with every pair that can bind at up to max_speed (the command's cap) or that speed.
  double prune_speed = desired_speed;
  for (int pass = 0;; ++pass) {
    count = 0;
    blocking = 0.0;
    desired = wanted;
    vertical_share.fill(0);
    // Beyond this distance 0.5 gamma h > 2 prune_speed + disturbance (below): the pair cannot bind.
    const double disturbance = c.disturbance_speed;
    const double binding = safety + (4.0 * prune_speed + 2.0 * disturbance) / gamma + 1e-6;
    for (const std::size_t j : list) {
      Vec3 away = fleet.positions[i] - fleet.positions[j];
      const double distance2 = away.squaredNorm();
      const bool alone = fleet.is_passive(j);  // i answers for the whole of dh/dt
      if (!alone && distance2 > binding * binding) continue;
      double distance = std::sqrt(distance2);
      if (distance < 1e-9) {
        // Coincident vehicles: split them along x, the lower id to -x (deterministic, no NaN).
        away = Vec3(id < fleet.ids[j] ? -1.0 : 1.0, 0.0, 0.0);
        distance = 0.0;
      } else {
        away *= 1.0 / distance;
      }
      const double h = distance - safety;  // barrier h_ij = |p_i - p_j| - D_s
      // With every bound <= 0 the origin is feasible, so the projection moves `desired` by at most its
      // length: a half-space that holds for every |v| <= 2 |desired| cannot bind.
      if (!alone && 0.5 * gamma * h > 2.0 * prune_speed + disturbance + 1e-9) continue;
      // dh/dt = away . (v_i - v_j) >= -gamma h, shared between the two: i answers for half of it, given
      // j's motion away from i (a neighbour moving out of the way lets a queue move on: the credit). Against
      // a passive j, i answers for all of it, j's measured motion towards i included.
      // The credit is j's *commanded* motion away (its last filtered set-point's velocity), not its measured
      // one: a neighbour told to brake or to turn is still moving away for a velocity time constant after
      // its command has stopped, and a credit from the measured velocity then closes the pair by the lag
      // (docs/avoidance.md, "The neighbour's credit"). Inside the safety distance it fades out, to none at
      // the separation itself, the distance judged `credit_lag` ahead at the pair's measured closing
      // speed: a command that says j moves away while the pair still closes has not been flown yet.
      const Vec3& vj = fleet.states[j].velocity;
      const double closing = std::max(0.0, away.dot(vj - fleet.states[i].velocity));
      const double inside = std::clamp(1.0 + (h - c.credit_lag * closing) / c.margin, 0.0, 1.0);
      const double neighbour = std::min(0.0, away.dot(fleet.command(j))) * inside;
      // A neighbour that holds still (commanded and measured speed under kHold: parked at its slot or its
      // coverage target) does nothing of its half while i moves: i answers for all of dh/dt, as against a
      // passive one, with j's measured motion. Not for stacked pairs, where the vertical share (below)
      // lets i approach at its floor whatever the condition says.
      const bool holding = !alone && desired_speed > kHold && std::abs(away.z()) <= kStacked &&
                           fleet.command(j).squaredNorm() < kHold * kHold && vj.squaredNorm() < kHold * kHold;
      double bound = alone || holding ? -gamma * h + away.dot(vj) : -0.5 * gamma * h + neighbour;
      // In wind, the command meets the condition with the drift the velocity loop may add to spare: i
      // answers for its own drift, j for its (a passive j's is in its measured velocity).
      if (disturbance > 0.0) bound += disturbance;
      if (bound < -2.0 * prune_speed - 1e-9) continue;  // the same argument
      constraint_neighbour[count] = fleet.ids[j];
      constraint_distance[count] = distance;
      constraints[count++] = {away, bound};
      // The vertical share. The climb rate answers a new command faster than the horizontal velocity, which
      // must tilt the vehicle first, so a command that meets the pair's condition by a sideways swerve while
      // it closes in vertically breaks it until the swerve is flown. Where the pair is stacked enough for
      // that to matter, the vertical part of the command must meet the condition alone, with the horizontal
      // velocity as measured.
      if (std::abs(away.z()) > kStacked) {
        const Vec3& vi = fleet.states[i].velocity;
        const double horizontal = away.x() * vi.x() + away.y() * vi.y();
        constraint_neighbour[count] = fleet.ids[j];
        constraint_distance[count] = distance;
        vertical_share[count] = 1;
        // Never stricter than a slow vertical approach (kSlowVertical): it stops a fast one, never asks for a
        // vertical escape, and leaves the final metres into a slot to the pair's condition (a slow approach
        // lags little). While i's measured horizontal motion closes in, that allowance fades out (gone at
        // kClosingHorizontal): no vertical approach at all then, since the horizontal motion cannot be
        // undone before the tilt (a climb that had met the condition must not turn into a descent).
        const double slow =
            kSlowVertical * std::clamp(1.0 - std::max(0.0, -horizontal) / kClosingHorizontal, 0.0, 1.0);
        constraints[count++] = {Vec3(0.0, 0.0, away.z() > 0.0 ? 1.0 : -1.0),
                                std::min(-slow, (bound - horizontal) / std::abs(away.z()))};
      }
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
    // The walls (FreeSpace): h_w = distance - clearance, and i answers for all of dh/dt >= -gamma_w h_w.
    // Their reach: the argument above (beyond clearance + 2 |desired| / gamma_w a wall cannot bind) needs the
    // origin feasible, which a neighbour inside the safety distance (a positive bound) breaks: the projection
    // may then move i much farther, towards the wall. The command is capped at max_speed, so that beyond
    // clearance + max_speed / gamma_w a wall holds whatever the projection gives.
    neighbour_count = count;
    if (fleet.walled()) {
      thread_local std::vector<FreeSpace::Wall> walls;
      const double clearance = fleet.space->clearance();
      const double wall_gain = c.wall_gain;
      const double reach_speed = std::max(2.0 * prune_speed, c.max_speed);
      fleet.space->walls_near(fleet.positions[i], clearance + reach_speed / wall_gain + 1e-6, walls, kMaxWalls);
      for (const FreeSpace::Wall& w : walls) {
        double bound = -wall_gain * (w.distance - clearance);
        if (c.disturbance_speed > 0.0) bound += c.disturbance_speed;
        if (bound < -reach_speed - 1e-9) continue;
        constraint_neighbour[count] = -1;
        constraint_distance[count] = std::numeric_limits<double>::infinity();  // never a neighbour that holds i
        constraints[count++] = {w.normal, bound};
      }
    }
    const std::span<const HalfSpace> built(constraints.data(), count);
    safe = project_velocity(desired, built);
    const double speed = safe.norm();
    if (pass == 1 || speed <= 2.0 * desired_speed + 1e-9) break;
    prune_speed = std::max(speed, c.max_speed);
  }
  const std::span<const HalfSpace> active(constraints.data(), count);
  if (count > neighbour_count && !meets(safe, active.subspan(neighbour_count))) {
    // The walls and the neighbours cannot all hold (i already inside a margin from several sides): the walls
    // win. The neighbours' constraints go, the farthest first, until what is left holds with the walls;
    // the neighbours keep their own share of every pair.
    std::array<std::size_t, kMaxConstraints> order{};
    for (std::size_t k = 0; k < neighbour_count; ++k) order[k] = k;
    std::sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(neighbour_count),
              [&](std::size_t a, std::size_t b) {
                if (constraint_distance[a] != constraint_distance[b]) return constraint_distance[a] < constraint_distance[b];
                return constraint_neighbour[a] != constraint_neighbour[b] ? constraint_neighbour[a] < constraint_neighbour[b]
                                                                          : a < b;
              });
    std::array<HalfSpace, kMaxConstraints> kept;
    for (std::size_t keep = neighbour_count; keep-- > 0;) {
      std::size_t n = 0;
      for (std::size_t k = 0; k < keep; ++k) kept[n++] = constraints[order[k]];
      for (std::size_t k = neighbour_count; k < count; ++k) kept[n++] = constraints[k];
      const std::span<const HalfSpace> reduced(kept.data(), n);
      safe = project_velocity(desired, reduced);
      if (meets(safe, reduced.subspan(keep))) break;
    }
    return safe;
  }
  // Vertical way out of a jam: a vehicle that the barrier holds to less than half the progress it wants
  // climbs or descends, by id order against the neighbours that hold it (the lower id climbs), so that a
  // symmetric crowd, where every horizontal way is shut, passes over and under itself.
  const double wanted_speed2 = desired.squaredNorm();
  // Not while the reference holds still (the follower has brought it to the end of the path: the final
  // approach into a slot or a target), where a vehicle held short by parked neighbours would climb away
  // from its goal.
  const bool settling = fleet.references[i].velocity.squaredNorm() < kHold * kHold;
  if (c.unblock_climb_speed > 0.0 && wanted_speed2 > 1e-4 && !settling) {
    const double progress = safe.dot(desired) / wanted_speed2;
    if (progress < 0.5) {
      double order = 0.0;
      for (std::size_t k = 0; k < count; ++k) {
        if (!vertical_share[k] && constraints[k].normal.dot(desired) < 0.0 && constraint_distance[k] < safety + c.margin + 0.1)
          order += id < constraint_neighbour[k] ? 1.0 : -1.0;
      }
      if (order != 0.0) {
        const double stuck = std::min(1.0, (0.5 - progress) / 0.5);
        desired.z() += std::copysign(stuck * c.unblock_climb_speed, order);
        safe = project_velocity(desired, active);
      }
    }
  }
  return safe;
}

}  // namespace ef::avoidance
