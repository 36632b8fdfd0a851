// Collision avoidance (the paper's III-C-3, "a circle of a radius that sets a safety margin around each
// UAV"), in two layers (docs/avoidance.md):
//  1. Reciprocal passing: pairs whose references would come closer than pass_distance at their closest
//     point of approach each shift their reference sideways by half the shortfall (the right-hand side of
//     the relative motion when head-on), only while the references are within pass_range of each other,
//     and slow to pass_speed for the manoeuvre. This is the minimum-deviation pass of Fig. 11.
//  2. A control-barrier-function safety filter on the velocity each vehicle's position loop is about to
//     command: the guarantee that keeps the *flown* trajectories apart whatever layer 1 did.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/messages.hpp"
#include "core/scenario.hpp"
#include "individual/avoidance/neighbour_grid.hpp"

namespace ef {

struct AvoidanceConfig {
  double separation = 0.5;  // vehicle.separation: centre-to-centre distance never to be crossed (m)
  // The barrier keeps the commanded motion outside separation + margin; the margin absorbs what the
  // vehicles' velocity tracking lags behind the command (m).
  double margin = 0.03;
  // gamma of the barrier condition dh/dt >= -gamma h (1/s). Kept at or below 1/(4 tau) for a velocity
  // response with time constant tau, so that the closing motion decays without overshoot.
  double barrier_gain = 1.2;
  // k_p / k_d of the position loop that turns a set-point into a commanded velocity,
  // v = v_sp + (k_p / k_d)(p_sp - p).
  double position_gain = 2.0;
  double max_speed = 1.0;  // commanded speeds are capped here (m/s)

  // Layer 1, reciprocal passing. Distance between two references at their closest approach below which
  // both shift sideways (m); <= 0 turns the layer off. Default: safety distance + 0.04 m.
  double pass_distance = 0.6;
  // The shift grows from 0 with the references pass_range apart to its full value at pass_full_range
  // (m). pass_range defaults to two separations, so that a vehicle more than two separations from any
  // other is back on its path (issue 3's Fig. 11 target).
  double pass_range = 1.0;
  double pass_full_range = 0.6;
  // Largest shift of one reference (m): separation / 2 + 0.03 by default.
  double max_pass_offset = 0.28;
  // Along-track speed of both vehicles while their references are within pass_range (m/s), reached by
  // braking over pass_brake_range beyond it (m), so that the sideways shift stays trackable.
  double pass_speed = 0.3;
  double pass_brake_range = 1.0;
  // Share of the shift that is vertical (0: horizontal only). Pairs lift apart by index order (the lower
  // index up), which spreads a crowd over a few altitudes.
  double vertical_share = 0.0;

  // Vertical speed with which a vehicle held still by the barrier climbs (lower index) or descends past
  // the neighbours that hold it (m/s); 0 turns it off.
  double unblock_climb_speed = 1.0;

  // Right-hand rule on the barrier's wanted velocity: a vehicle closing in on a neighbour nearer than
  // right_hand_range turns its wanted velocity to the right, by right_hand_angle when the neighbour is
  // straight ahead at the safety distance. 0 turns it off (both angles). Layer 1 resolves two-vehicle encounters
  // before the barrier binds; in a crowd (layer 1 hands over) this turn is what makes the vehicles
  // circulate round the jam, as at a roundabout, instead of pressing into it: 1.2 rad (69 degrees) took
  // the 16-UAV antipodal swap from 15.8 s (0.4 rad) to 11.8 s. Sensitive (docs/avoidance.md, "Open"):
  // 1.3 and 1.4 rad broke the separation in fleet20-obstacles, and 1.3 missed the 3x bound.
  double right_hand_angle = 1.2;  // rad
  // The angle while layer 1 holds the pass (a two-vehicle encounter, authority 1): a mild turn, so that
  // the pass stays the minimum-deviation one. Blended towards right_hand_angle as layer 1 hands over.
  double pass_right_hand_angle = 0.4;  // rad
  double right_hand_range = 1.0;  // m
};

// The filter's settings from the scenario's `vehicle:` block.
AvoidanceConfig avoidance_config(const VehicleConfig& vehicle);

namespace detail {
// Layer 1 for one ordered pair (i, j) of references (safety_filter.cpp computes it once per pair and call).
struct PassConflict {
  bool active = false;
  double distance = 0.0;          // |q_j - q_i|
  Vec3 away = Vec3::Zero();       // unit: from q_j towards q_i
  Vec3 direction = Vec3::Zero();  // unit: i's shift
  double shift = 0.0;             // i's full shift (m)
};

// The barrier layer's per-vehicle problem, min |v - nominal|^2 subject to normals[k] . v >= bounds[k]
// (unit normals, at most 16 constraints): exact, by the incremental (Seidel) method; Hildreth's method where
// the constraints cannot all hold.
// Exposed so that tests can check it against an independent solver.
Vec3 project_velocity(const Vec3& nominal, std::span<const Vec3> normals, std::span<const double> bounds);
}  // namespace detail

class SafetyFilter {
 public:
  explicit SafetyFilter(AvoidanceConfig config);

  // Replaces, in place, every set-point that needs it: a vehicle in a passing manoeuvre gets its shifted
  // reference (position + offset, slowed velocity); a command that would still bring its vehicle too
  // close to a neighbour becomes position = the vehicle's position, velocity = the nearest safe velocity
  // (a small QP per vehicle). states[i] and setpoints[i] are the same vehicle. Set-points are read as
  // references: position the point of the path to track, velocity its motion. Memoryless: the fleet may
  // change between calls.
  //
  // passive (empty, or one per vehicle): a non-zero entry marks a vehicle that ignores its set-point
  // (landing, say). Its set-point is left alone, and a vehicle near it answers alone for their distance
  // against its measured motion (dh/dt >= -gamma h in full, not half of it), since it will not do its share.
  void filter(std::span<const VehicleState> states, std::span<Setpoint> setpoints,
              std::span<const std::uint8_t> passive = {});

  // How many set-points the last call changed.
  std::size_t modified() const { return modified_; }
  // How many of them the barrier (layer 2) changed.
  std::size_t constrained() const { return constrained_; }
  const AvoidanceConfig& config() const { return config_; }
  // The distance the barrier keeps: separation + margin.
  double safety_distance() const { return config_.separation + config_.margin; }
  // The reference shift of vehicle i in the last call (zero outside a passing manoeuvre).
  const Vec3& pass_offset(std::size_t i) const { return offset_[i]; }
  // Layer 1's speed factor of vehicle i in the last call (1: not slowed for a pass).
  double pass_speed_scale(std::size_t i) const { return speed_scale_[i]; }

 private:
  AvoidanceConfig config_;
  NeighbourGrid grid_;
  std::vector<Vec3> positions_;
  std::vector<Vec3> nominal_;
  std::vector<Setpoint> references_;
  std::vector<double> speed_scale_;
  std::vector<double> authority_;  // layer 1's share of each vehicle's passes (crowd handover)
  std::vector<Vec3> offset_;
  std::vector<std::size_t> neighbours_;      // all lists, flat
  std::vector<std::size_t> neighbour_begin_;  // list of i: [begin[i], end[i])
  std::vector<std::size_t> neighbour_end_;
  std::vector<std::pair<double, std::size_t>> candidates_;  // one query's (squared distance, index)
  // Layer 1's active conflicts (neighbour, conflict), those of vehicle i in [pass_begin_[i], pass_begin_[i + 1]).
  std::vector<std::pair<std::size_t, detail::PassConflict>> pass_;
  std::vector<std::size_t> pass_begin_;
  std::size_t modified_ = 0;
  std::size_t constrained_ = 0;
};

}  // namespace ef
