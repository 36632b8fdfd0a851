// The small value types that the blocks exchange (DESIGN.md): the only seam between the Group System,
// the Individual Systems and the vehicles. Plain data, no pointers, so that a block can move to another
// process (one per UAV, over a middleware) without being rewritten.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/vec.hpp"

namespace ef {

// The measured state of one vehicle (what a motion-capture system plus the IMU would report).
struct VehicleState {
  int vehicle = -1;                     // the vehicle's index in the fleet (as in Goal and Assignment)
  double time = 0.0;
  Vec3 position = Vec3::Zero();         // inertial frame, z up (m)
  Vec3 velocity = Vec3::Zero();         // inertial frame (m/s)
  Eigen::Matrix3d attitude = Eigen::Matrix3d::Identity();  // R: body to inertial
  Vec3 body_rates = Vec3::Zero();       // Omega, body frame (rad/s)
};

// What the Individual System's path follower (and avoidance) asks of the position controller.
struct Setpoint {
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  Vec3 acceleration = Vec3::Zero();  // feed-forward, may be zero
  double yaw = 0.0;
  // Set by the safety filter where it replaces the set-point by a velocity command (position = the
  // vehicle's own): the position loop flies that velocity alone, its horizontal integrators reset, since
  // there is no position reference for them to trim (docs/avoidance.md, "The position integrators").
  bool velocity_command = false;
};

// A goal sent by the Group System to one vehicle's Individual System.
struct Goal {
  int vehicle = -1;
  Vec3 position = Vec3::Zero();
  enum class Kind : std::uint8_t { coverage, event, land } kind = Kind::coverage;
  int event = -1;  // the event served, for Kind::event
  // Kind::event: where the UAV flies and holds instead of `position` (its slot, which its arrival is still
  // judged by): within vehicle.arrival_radius of it (dispatch/hover_point.hpp), or, while it waits for its
  // turn to go in or flies in round parked UAVs, a hold-back point or a waypoint (dispatch/entry_order.hpp).
  // None: it holds at `position`.
  std::optional<Vec3> hover;
};

// An event: somewhere in the domain, needing `uavs` UAVs (the paper's m).
struct Event {
  int id = -1;
  double time = 0.0;
  Vec3 position = Vec3::Zero();
  int uavs = 1;
};

// First come, first served (paper II): whether the event that appeared at time_a with id_a came before
// the one at (time_b, id_b). By time, then id.
inline bool came_before(double time_a, int id_a, double time_b, int id_b) {
  return time_a < time_b || (time_a == time_b && id_a < id_b);
}
inline bool came_before(const Event& a, const Event& b) { return came_before(a.time, a.id, b.time, b.id); }

// An Individual System's report that its vehicle is at the slot of the event it was sent to (within
// vehicle.arrival_radius of its goal): the Group System counts it towards the event's m arrivals.
struct Arrival {
  int vehicle = -1;
  int event = -1;
  double time = 0.0;
  Vec3 position = Vec3::Zero();  // flight coordinates
};

// The Event Handling module's decision: which vehicles serve an event, and where each one goes.
struct Assignment {
  int event = -1;
  std::vector<int> vehicles;
  std::vector<Vec3> slots;  // one goal per vehicle, same order
};

}  // namespace ef
