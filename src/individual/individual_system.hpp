// One UAV's Individual System (the paper's Fig. 4): Path Planning -> Control & Avoidance -> UAV. It takes a
// Goal (the only message the Group System sends it), has it planned, follows the path, and flies the full
// quadcopter model; it reports its state and its arrival at an event's slot. Collision avoidance needs
// the neighbours' messages, so whoever wires the fleet applies the safety filter between control() and
// step(). It holds no scenario and no pointer into any other block.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/free_space.hpp"
#include "core/messages.hpp"
#include "individual/control/flight_stack.hpp"
#include "individual/external_vehicle.hpp"
#include "individual/following/path_follower.hpp"
#include "individual/planning/path_planner.hpp"
#include "vehicle/quadcopter_params.hpp"
#include "vehicle/sensor.hpp"
#include "vehicle/wind.hpp"

namespace ef::individual {

struct IndividualConfig {
  vehicle::QuadcopterParams params;    // the airframe (vehicle.model, vehicle.layout)
  control::ControlGains gains;         // the PID cascade
  following::FollowerConfig follower;  // the path follower and its velocity profile
  double arrival_radius = 0.1;         // vehicle.arrival_radius: at the goal within this distance (m)
  // The scenario's faults (scenario.md, "Faults"): what this system measures, and the air its vehicle flies
  // in; `seed` (the scenario's) and the vehicle's index give each vehicle its own draws. `altitude`: the
  // flight altitude, for the turbulence's scales.
  SensingConfig sensing;
  WindConfig wind;
  std::uint64_t seed = 1;
  double altitude = 1.0;
  // The walls the vehicle keeps its clearance from (shared by the fleet; null or without walls: none). The
  // follower's reference is clamped into the clear part (FreeSpace::clamp), whatever the path says.
  std::shared_ptr<const FreeSpace> space;
  // The vehicle is flown by a flight controller of its own (external_vehicle.hpp: a Crazyflie behind
  // Crazyswarm2): no flight stack is simulated, the state is what observe() measured, and step() hands
  // the set-point on (command()). Sensing, wind and rotor faults are the real vehicle's then.
  bool external_vehicle = false;
};

// The configuration the scenario's `vehicle:` block gives, with the named model and its gains.
IndividualConfig individual_config(const VehicleConfig& vehicle);

class IndividualSystem {
 public:
  // `vehicle`: the vehicle's index in the fleet (VehicleState::vehicle), `id` its name. The vehicle starts
  // hovering at `start` (flight coordinates) at time 0.
  IndividualSystem(int vehicle, std::string id, const IndividualConfig& config, const Vec3& start);

  // A new goal from the Group System: plan and start following. Returns false when no path exists (the
  // vehicle then holds where it is).
  bool set_goal(const Goal& goal, planning::PathPlanner& planner);
  // A given path instead of a goal (the reference paths of `track`): follow it from its first point.
  void follow(std::vector<Vec3> waypoints);
  // Path following at the control rate (100 Hz): the set-point for the current state, its position in the
  // clear part of the free space (a reference that would leave it is clamped, and its motion towards the
  // wall it was clamped at removed).
  Setpoint control();
  // How many goals could not be planned for (the vehicle then held where it was).
  int planning_failures() const { return planning_failures_; }
  // One 1 ms step of the flight stack (controllers + dynamics) with the (filtered) set-point, in the wind,
  // the position loop flying on the measurement.
  void step(const Setpoint& setpoint);
  // The same step in parts, for stepping a fleet's physics together (control/flight_stack.hpp,
  // begin_step): step() is begin_step, then (if it returned true) the flight stack's physics, then end_step.
  bool begin_step(const Setpoint& setpoint, bool mix_later = false);
  void end_step() { stack_.end_step(); }
  control::FlightStack& flight_stack() { return stack_; }

  // The true state (what the metrics, the arrivals and the Group System see); of an external vehicle,
  // the state last measured.
  VehicleState state() const {
    if (external_) return external_->state(vehicle_, external_time_);
    VehicleState s = stack_.state();
    s.vehicle = vehicle_;
    return s;
  }
  // What this Individual System measures of itself (sensing): the state its follower, its position loop
  // and the safety filter use. The true state when the scenario has no `sensing`.
  VehicleState measured_state() const {
    VehicleState s = state();
    if (external_) return s;
    if (sensor_) {
      s.position = sensor_->measured().position;
      s.velocity = sensor_->measured().velocity;
    }
    return s;
  }
  // The arrival report, while the vehicle is within arrival_radius of an event goal.
  std::optional<Arrival> arrival() const;

  bool airborne() const {
    if (external_) return external_->mode() != ExternalVehicle::Mode::landed;
    return stack_.mode() != control::FlightMode::landed;
  }
  // Landing, landed, or falling with its motors cut: it flies no set-point any more.
  bool landing_or_landed() const {
    if (external_) return external_->mode() != ExternalVehicle::Mode::flying;
    return stack_.mode() != control::FlightMode::flying;
  }
  // It flies the set-points it is given now: flying, its link up, and not held by its watchdog. A vehicle
  // that does not is passive to the safety filter: its neighbours keep the distance alone.
  bool obeys_setpoints() const {
    if (external_) return external_->mode() == ExternalVehicle::Mode::flying && link_up_;
    return stack_.mode() == control::FlightMode::flying && link_up_ &&
           stack_.supervisor().verdict() == control::SupervisorVerdict::nominal;
  }

  // Faults (scenario.md, "Faults"): the link that carries the set-points to the vehicle (down: the flight
  // stack gets none, and its supervisor's watchdog acts), and one rotor's thrust efficiency.
  void set_link(bool up) { link_up_ = up; }
  bool link_up() const { return link_up_; }
  void set_rotor_efficiency(int rotor, double efficiency);
  const control::Supervisor& supervisor() const { return stack_.supervisor(); }
  void land() {
    if (external_) external_->land(external_time_);
    else stack_.land(0.0);
    follower_.reset();
  }
  // Back in service after a failure is cleared: a fresh take-off, hovering at `altitude_z` above where it
  // landed.
  void restart(double altitude_z);

  int vehicle() const { return vehicle_; }
  const std::string& id() const { return id_; }
  const Goal& goal() const { return goal_; }
  bool has_goal() const { return has_goal_; }
  // The waypoints still to fly.
  std::vector<Vec3> remaining_path() const;
  double distance_to_goal() const { return has_goal_ ? (state().position - goal_.position).norm() : 0.0; }
  // The path being followed: done when its end is reached (within arrival_radius).
  bool path_finished() const { return follower_ && follower_->finished(); }
  std::optional<Vec3> path_end() const {
    return follower_ ? std::optional<Vec3>(follower_->end_point()) : std::nullopt;
  }

  // An external vehicle (IndividualConfig::external_vehicle): its pose measured at `stamp` (the
  // measurement's clock), taken at mission time `time`; and the command its last step() handed on (none:
  // nothing to send, landed or its link down).
  bool external() const { return external_.has_value(); }
  void observe(const Vec3& position, const Eigen::Matrix3d& attitude, double stamp, double time);
  const std::optional<Setpoint>& external_command() const { return external_command_; }

 private:
  int vehicle_;
  std::string id_;
  IndividualConfig config_;
  control::FlightStack stack_;
  std::optional<following::PathFollower> follower_;
  Goal goal_;
  bool has_goal_ = false;
  Setpoint hold_;
  int planning_failures_ = 0;
  bool link_up_ = true;
  std::optional<vehicle::Sensor> sensor_;
  std::optional<vehicle::Wind> wind_;
  std::optional<ExternalVehicle> external_;
  double external_time_ = 0.0;
  std::optional<Setpoint> external_command_;
};

}  // namespace ef::individual
