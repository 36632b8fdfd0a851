// The avoidance block's settings (docs/avoidance.md): the barrier's distance and gain, the passing layer's
// ranges and speeds, and the deadlock breakers. One value for every vehicle of a fleet.
#pragma once

#include "core/scenario.hpp"

namespace ef::avoidance {

struct AvoidanceConfig {
  double separation = 0.5;  // vehicle.separation: centre-to-centre distance never to be crossed (m)
  // The barrier keeps the commanded motion outside separation + margin; the margin absorbs what the
  // vehicles' velocity tracking lags behind the command (m).
  double margin = 0.03;
  // gamma of the barrier condition dh/dt >= -gamma h (1/s). Kept at or below 1/(4 tau) for a velocity
  // response with time constant tau, so that the closing motion decays without overshoot.
  double barrier_gain = 1.4;
  // How far ahead (s) the neighbour's credit judges the pair: the credit fades out over the margin inside
  // the safety distance, with the distance taken this far ahead at the pair's measured closing speed. A
  // pair that closes faster than its commands say (a command not yet flown) loses the credit before it
  // reaches the safety distance. About the velocity loop's settling (1 / k_d = 0.17 s, plus the tilt).
  double credit_lag = 0.2;
  // k_p / k_d of the position loop that turns a set-point into a commanded velocity,
  // v = v_sp + (k_p / k_d)(p_sp - p).
  double position_gain = 2.0;
  // 1 / k_d of the same loop: a feed-forward acceleration a_sp adds a_sp / k_d to that velocity,
  // v = v_sp + (k_p / k_d)(p_sp - p) + a_sp / k_d (the follower's curves and speed ramps).
  double acceleration_gain = 1.0 / 6.0;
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
  // Share of the shift that is vertical (0: horizontal only). Pairs lift apart by id order (the lower
  // id up), which spreads a crowd over a few altitudes.
  double vertical_share = 0.0;

  // Vertical speed with which a vehicle held still by the barrier climbs (lower id) or descends past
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

  // Distance the barrier keeps every vehicle from the walls: the domain's sides, blocked cells and obstacle
  // boxes (m). It absorbs the velocity tracking's lag as `margin` does between vehicles; FreeSpace caps it
  // at 0.4 of the smallest cell edge, so that every free cell centre stays clear.
  double wall_clearance = 0.05;
  // gamma of the wall barrier dh/dt >= -gamma h (1/s): a wall does not move, so the vehicle answers for
  // all of it.
  double wall_gain = 1.2;

  // The speed a disturbance may add to a commanded velocity (m/s; 0 in still air): a safety filter's
  // velocity command is flown by the velocity loop alone, whose steady error under a wind's drag is
  // (C/m) |v_air| / kd. Every pair's and wall's condition is asked of the command with this much to
  // spare (sim/fault_margin.hpp), so that the flown motion still meets it.
  double disturbance_speed = 0.0;
  // The distance the barrier keeps: separation + margin.
  double safety_distance() const { return separation + margin; }
  bool passing() const { return pass_distance > 0.0; }
};

// The filter's settings from the scenario's `vehicle:` block.
AvoidanceConfig avoidance_config(const VehicleConfig& vehicle);

// The checks every entry point makes on a configuration (asserted).
void assert_valid(const AvoidanceConfig& config);

}  // namespace ef::avoidance
