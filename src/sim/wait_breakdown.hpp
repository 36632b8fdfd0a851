// Where an event's waiting time goes: the wait split into parts that sum to it exactly, measured on the
// flight of its m-th (last-arriving) UAV from the recorded positions (flight_log.hpp). docs/mission.md,
// "Where the waiting time goes", defines the parts and gives the figures.
//
//   wait = queued + flight
//   queued   event time -> the m-th UAV's goal is sent
//   flight   = straight + acceleration + follower_acceleration + detour    (a model: rest-to-rest along
//              + avoidance + final_approach + remainder                      the planned path; then measured)
//
// The model flight: the planned path (length L; D the straight line from the UAV's position at dispatch
// to its slot) flown from rest to rest at max_speed v, speeding up at a' and braking at a (a' = a for the
// airframe; the follower speeds up at FollowerConfig::speed_up), arriving when within arrival_radius of
// the end. Its time tau(L; a) is split into
//   straight               D / v
//   detour                 (L - D) / v
//   acceleration           tau(L; a_airframe) - L / v   (a_airframe: the flight stack's limit, tilt-bound)
//   follower_acceleration  tau(L; a_follower) - tau(L; a_airframe)  (the follower plans with a_follower)
// The rest, flight - tau(L; a_follower), is measured against the same model (a = a_follower) from the
// samples: s(t) the progress along the planned path (arc length of the nearest point), t_w the first
// sample within approach_radius of the slot, t_a the arrival.
//   final_approach  (t_a - t_w) - (the model's time from L - approach_radius to its arrival)
//   avoidance       over each sample interval before t_w: (interval - the model's time for the progress
//                   made in it) x the share of its control ticks at which the safety filter changed the
//                   set-point
//   remainder       whatever is left: the same excess over the intervals the filter left alone (the
//                   follower's own slow-downs, tracking lag, a UAV already moving when sent), and the
//                   sampling mismatch at both ends. It makes the parts sum to the wait exactly.
#pragma once

#include <optional>
#include <vector>

#include "sim/flight_log.hpp"

namespace ef::sim {

struct WaitModel {
  double max_speed = 1.0;            // vehicle.max_speed (m/s)
  double airframe_acceleration = 0;  // the flight stack's horizontal limit (m/s^2)
  double follower_acceleration = 0;  // what the path follower plans with (m/s^2): its braking
  double follower_speed_up = 0;      // and its speeding up (0: follower_acceleration)
  double arrival_radius = 0.1;       // vehicle.arrival_radius (m)
  double approach_radius = 0.3;      // the final approach starts within this distance of the slot (m)
};

// The parts of one wait, or their means over events (s).
struct WaitParts {
  double queued = 0.0;
  double straight = 0.0;
  double acceleration = 0.0;
  double follower_acceleration = 0.0;
  double detour = 0.0;
  double avoidance = 0.0;
  double final_approach = 0.0;
  double remainder = 0.0;
  // Not a part (it overlaps final_approach): time within the final approach at which the filter was on.
  double approach_filtered = 0.0;
  double sum() const {
    return queued + straight + acceleration + follower_acceleration + detour + avoidance + final_approach + remainder;
  }
};

// Time from rest to rest over `length` with speed limit `speed` and acceleration `acceleration`, and the
// time at which that profile has covered `progress` (clamped to [0, length]).
double rest_to_rest_time(double length, double speed, double acceleration);
double rest_to_rest_time_at(double progress, double length, double speed, double acceleration);
// The same, speeding up at `speed_up` and braking at `brake` (the symmetric profile where they are equal).
double rest_to_rest_time(double length, double speed, double speed_up, double brake);
double rest_to_rest_time_at(double progress, double length, double speed, double speed_up, double brake);
// Progress along a polyline: arc length of the point of `path` nearest to `p` (the first such point).
double path_progress(const std::vector<Vec3>& path, const Vec3& p);

// The parts of one event's wait (event at `event_time`, served after `waiting_time`), from the flight of
// its m-th UAV, whose arrival ends the wait. The parts sum to waiting_time (to rounding).
WaitParts break_down_wait(double event_time, double waiting_time, const Flight& last, const WaitModel& model);

struct EventWait {
  int event = -1;
  double time = 0.0;                    // when it appeared
  std::optional<double> waiting_time;   // empty: not served
};

struct EventParts {
  int event = -1;
  WaitParts parts;
};

struct WaitBreakdown {
  int events = 0;        // served events broken down
  int missing = 0;       // served events without a recorded flight that ends their wait (none expected)
  double mean_waiting_time = 0.0;  // over the events broken down
  WaitParts mean;        // the parts' means; mean.sum() == mean_waiting_time to rounding
  std::vector<EventParts> per_event;  // each event broken down, in the order of `events`
};

// Every served event's wait, from its flight that arrived last at or before the event's serving time.
WaitBreakdown break_down_waits(const std::vector<EventWait>& events, const std::vector<Flight>& flights,
                               const WaitModel& model);

}  // namespace ef::sim
