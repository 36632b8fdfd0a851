// The path follower of the paper's III-C-2: the position error is corrected along the normal of the
// current segment (eq. (6), cross-track), the velocity set-point lies along the segment's tangent with the
// speed of the velocity profile (eq. (7)), and the follower moves on when the distance left along the
// segment is at most c_error (ERRATA note 5).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "core/messages.hpp"
#include "core/scenario.hpp"
#include "core/vec.hpp"
#include "individual/following/velocity_profile.hpp"

namespace ef::following {

struct FollowerConfig {
  ProfileConfig profile;
  double switch_distance = 0.1;   // c_error (m)
  // Along-track acceleration and deceleration the follower plans with (m/s^2). It looks ahead along the
  // profile so that the vehicle is already slow when it reaches a sharp turn or the end of the path.
  // Well under the ~3.6 m/s^2 that a 20 degree tilt limit gives (anchors.md, firmware velocity loop).
  double max_acceleration = 1.0;
  // Along-track acceleration when speeding up (m/s^2): from hover, or after a turn, the follower may ask for
  // more than it brakes with, still well under the airframe's limit. Measured (docs/mission.md, "Where the
  // waiting time goes"): 2 m/s^2 cuts the low-load wait by 0.25 s; braking stays at max_acceleration.
  double speed_up = 2.0;
  bool curvature_feedforward = true;  // centripetal acceleration v^2/r towards the circumcentre
};

// The follower's settings from the scenario's `vehicle:` block.
FollowerConfig follower_config(const VehicleConfig& vehicle);

// The open polyline a vehicle actually flies for one `paths:` entry (scenario.md, "Paths"). The loaded
// PathSpec::polyline is already in flight order (start point first, `reverse` applied); a closed path is
// then run `laps` full turns and ends where it started. Consecutive duplicate points are dropped.
std::vector<Vec3> flight_path(const PathSpec& path);

// The reported cross-track error (ERRATA note 5): distance from p to the nearest point of the whole
// reference polyline (with the closing segment when `closed`).
double cross_track_error(std::span<const Vec3> polyline, bool closed, const Vec3& p);

class PathFollower {
 public:
  // `waypoints`: an open polyline with at least one point (see flight_path()).
  PathFollower(std::vector<Vec3> waypoints, FollowerConfig config);

  // The set-point for the current measured state. Call once per control period, in time order.
  Setpoint update(const VehicleState& state);

  // True once the vehicle has reached the last segment's end: the set-point then holds the end point.
  bool finished() const { return finished_; }
  // Index i of the current segment, from waypoint i to waypoint i + 1.
  std::size_t segment() const { return segment_; }
  const std::vector<Vec3>& waypoints() const { return waypoints_; }
  const Vec3& end_point() const { return waypoints_.back(); }
  // Speed allowed at each waypoint: the profile of eq. (7), lowered so that the vehicle can brake with
  // max_acceleration before every slower waypoint; 0 at the end.
  const std::vector<double>& speed_limits() const { return speed_limits_; }
  // eq. (6): the component of the position error normal to the current segment (m).
  double segment_cross_track(const Vec3& p) const;

 private:
  Vec3 tangent(std::size_t i) const;
  double remaining(std::size_t i, const Vec3& p) const;

  std::vector<Vec3> waypoints_;
  FollowerConfig config_;
  std::vector<double> speed_limits_;
  std::vector<Vec3> curvature_;  // per waypoint, towards the circumcentre, 1/r long
  std::size_t segment_ = 0;
  bool finished_ = false;
  bool started_ = false;
  double last_time_ = 0.0;
  double last_speed_ = 0.0;
};

}  // namespace ef::following
