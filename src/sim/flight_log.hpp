// What a mission keeps of every flight to an event's slot, for the waiting-time breakdown
// (wait_breakdown.hpp): when the UAV was sent, from where, on which planned path, its 50 Hz positions
// until it arrived, and at how many of its control ticks the safety filter changed its set-point. It only
// observes: nothing in it feeds back into the mission.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "core/vec.hpp"

namespace ef::sim {

// One sample of a flight: the position at `time`, and the share (0..1) of the control ticks since the
// previous sample at which the safety filter changed this vehicle's set-point.
struct FlightSample {
  double time = 0.0;
  Vec3 position = Vec3::Zero();
  double filtered = 0.0;
};

struct Flight {
  int event = -1;
  int vehicle = -1;
  double dispatched = 0.0;          // when the goal was sent (s)
  Vec3 start = Vec3::Zero();        // where the vehicle was then (flight coordinates)
  Vec3 slot = Vec3::Zero();         // its goal
  std::vector<Vec3> path;           // the planned waypoints, from `start` to `slot`
  std::vector<FlightSample> samples;  // after `dispatched`, in time order, until the arrival
  std::optional<double> arrived;    // the arrival report's time; none if the flight was cut short
};

class FlightLog {
 public:
  explicit FlightLog(std::size_t vehicles) : open_(vehicles, -1), ticks_(vehicles, 0), filtered_(vehicles, 0) {}

  // A vehicle is sent to an event's slot: a new flight (one still open for the vehicle ends unfinished).
  void dispatched(int vehicle, int event, double time, const Vec3& start, const Vec3& slot, std::vector<Vec3> path);
  // The vehicle got another goal (coverage, or a landing): its open flight, if any, ends unfinished.
  void cancelled(int vehicle);
  // A control tick of the vehicle: did the safety filter change its set-point?
  void control_tick(int vehicle, bool filtered);
  // The 50 Hz sample of the vehicle's position.
  void sample(int vehicle, double time, const Vec3& position);
  // The vehicle's arrival report at its open flight's slot: the flight ends.
  void arrived(int vehicle, double time);

  const std::vector<Flight>& flights() const { return flights_; }

 private:
  std::vector<Flight> flights_;
  std::vector<long> open_;      // per vehicle: index of its open flight, or -1
  std::vector<int> ticks_;      // per vehicle: control ticks since the last sample
  std::vector<int> filtered_;   // of them, those the filter changed
};

}  // namespace ef::sim
