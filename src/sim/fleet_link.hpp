// The mission's reach to its Individual Systems (Fig. 1's arrow from the Group System to the UAVs and
// back): what the mission's clock reads of each UAV, the commands it sends, and one control period of the
// whole fleet. Two implementations: in one process (local_fleet.hpp), and one process per UAV over DDS
// (bridge/remote_fleet.hpp). The mission's bookkeeping is the same for both.
//
// Reads give the state as of the end of the last control period (and, for the remote fleet, what the
// commands sent since then are known to change); commands take effect before the next control period.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/messages.hpp"
#include "core/vec.hpp"
#include "individual/control/supervisor.hpp"

namespace ef::sim {

// The mission's control period: the path followers, the avoidance and the arrival reports run once every
// this many 1 ms physics steps (100 Hz, the position loop's rate).
constexpr int kStepsPerControlPeriod = 10;

// What became of a goal: planned or not, from where, on which path (the flight log's dispatch).
struct GoalOutcome {
  Goal goal;
  bool planned = false;
  Vec3 from = Vec3::Zero();
  std::vector<Vec3> path;  // from the vehicle's position, then the waypoints planned
  // The UAV already flew to this event's slot: only where it holds changed, and it is the same flight.
  bool same_flight = false;
};

// Whether `goal` only moves where a UAV whose goal is `old` holds (GoalOutcome::same_flight).
inline bool same_flight(const Goal& old, const Goal& goal) {
  return goal.kind == Goal::Kind::event && old.kind == goal.kind && old.event == goal.event &&
         old.position == goal.position;
}

// One control period's outcome: which vehicles fly it, what the safety filter did to each, and the
// arrivals the Individual Systems reported (their time is the period's start).
struct PeriodReport {
  std::vector<GoalOutcome> goals;     // goals sent before the period whose outcome was not known at once
  std::vector<std::size_t> flying;    // by vehicle index, ascending
  std::vector<std::uint8_t> changed;  // per flying vehicle: the filter changed its set-point
  std::vector<Arrival> arrivals;      // in vehicle order
};

// Wall-clock seconds spent in the Individual Systems' parts so far (the progress line; never a result).
struct LinkTimes {
  double following = 0.0;  // path followers
  double avoidance = 0.0;  // the safety filter
  double planning = 0.0;   // grid A* and shortcuts for new goals
};

class FleetLink {
 public:
  virtual ~FleetLink() = default;

  virtual std::size_t size() const = 0;
  virtual const std::string& id(std::size_t v) const = 0;
  virtual VehicleState state(std::size_t v) const = 0;  // the true state
  virtual bool airborne(std::size_t v) const = 0;
  virtual bool landing_or_landed(std::size_t v) const = 0;
  virtual bool link_up(std::size_t v) const = 0;
  virtual control::SupervisorVerdict verdict(std::size_t v) const = 0;
  virtual bool degraded(std::size_t v) const = 0;
  virtual bool has_goal(std::size_t v) const = 0;
  virtual Goal goal(std::size_t v) const = 0;
  virtual std::vector<Vec3> remaining_path(std::size_t v) const = 0;
  virtual double distance_to_goal(std::size_t v) const = 0;
  virtual int planning_failures(std::size_t v) const = 0;

  // A goal to plan and follow. The outcome when it is known at once (in one process); otherwise it comes
  // with the next period's report.
  virtual std::optional<GoalOutcome> set_goal(const Goal& goal) = 0;
  virtual void land(std::size_t v) = 0;
  virtual void restart(std::size_t v, double altitude_z) = 0;
  virtual void set_link(std::size_t v, bool up) = 0;
  virtual void set_rotor_efficiency(std::size_t v, int rotor, double efficiency) = 0;

  // A control period begins at time t: each flying UAV's path follower, the safety filter (each UAV from
  // its neighbours' messages), the arrival reports.
  virtual void begin_period(double t, PeriodReport& report) = 0;
  // One 1 ms step of every vehicle flying this period (controllers and dynamics).
  virtual void step() = 0;
  // `count` steps within one control period, as `count` calls of step(). With `positions`: the true
  // position of each vehicle of `flying` (the period's report's) after each step, positions[s * flying.size()
  // + k] after step s. One call lets a fleet step each vehicle through the period on its own (local_fleet.hpp).
  virtual void step_period(int count, const std::vector<std::size_t>& flying, std::vector<Vec3>* positions) {
    if (positions) positions->clear();
    for (int s = 0; s < count; ++s) {
      step();
      if (positions)
        for (const std::size_t v : flying) positions->push_back(position(v));
    }
  }
  // A flying vehicle's true position after the last step().
  virtual Vec3 position(std::size_t v) const = 0;

  virtual LinkTimes times() const = 0;
};

}  // namespace ef::sim
