// One vehicle's flight stack: the quadcopter model plus the Crazyflie-style control cascade (position PID
// at 100 Hz, attitude and rate PID at 500 Hz, physics at 1 kHz). This is what the path follower, the
// avoidance and the simulator drive: give a Setpoint, advance exactly 1 ms, read the VehicleState.
#pragma once

#include <cstdint>

#include "core/messages.hpp"
#include "core/vec.hpp"
#include "individual/control/attitude_controller.hpp"
#include "individual/control/position_controller.hpp"
#include "individual/control/supervisor.hpp"
#include "vehicle/quadcopter.hpp"
#include "vehicle/quadcopter_params.hpp"
#include "vehicle/rotation.hpp"

namespace ef::control {

struct ControlGains {
  PositionGains position;
  AttitudeGains attitude;
};

// Gains tuned for the crazyflie2 model and the 1 m/s tracking use (see flight_stack.cpp for the design).
ControlGains default_gains();
// The same design with the rate loop's derivative gain placed for this vehicle's motor lag
// (default_gains(crazyflie2()) == default_gains()).
ControlGains default_gains(const vehicle::QuadcopterParams& params);

// What the closed loop can achieve: for the avoidance's braking budget and the follower's speed choice.
struct FlightLimits {
  double max_tilt = 0.0;                     // rad
  double max_horizontal_acceleration = 0.0;  // m/s^2 at the tilt limit, holding altitude
  double max_climb_acceleration = 0.0;       // m/s^2 upwards beyond hovering
  double max_descent_acceleration = 0.0;     // m/s^2 downwards
  double response_time = 0.0;                // s: lag from a new set-point to full deceleration
  // Distance to stop from `speed` (m/s) horizontally: the response lag at full speed plus v^2 / (2 a_max).
  double braking_distance(double speed) const;
};

enum class FlightMode : std::uint8_t {
  flying,   // following set-points
  landing,  // descending where it was when land() was called, set-points ignored
  landed,   // on the ground, motors off; the state no longer changes
  disarmed  // motors off in the air: falls until the ground, then landed
};

class FlightStack {
 public:
  static constexpr double step_seconds = 0.001;  // one step() = 1 ms of simulated time
  static constexpr int position_period = 10;     // position loop every 10th step (100 Hz)
  static constexpr int attitude_period = 2;      // attitude and rate loops every 2nd step (500 Hz)
  static_assert(position_period % attitude_period == 0);
  static constexpr double landing_speed = 0.3;   // m/s

  // `physics_substeps`: RK4 steps per 1 ms (1: physics at 1 kHz).
  // Uses default_gains(params).
  explicit FlightStack(const vehicle::QuadcopterParams& params);
  FlightStack(const vehicle::QuadcopterParams& params, const ControlGains& gains, int physics_substeps = 1);

  // Hovering at `position` with heading `yaw`, rotors at hover speed, controllers reset, clock at `time`.
  void reset_hover(const Vec3& position, double yaw = 0.0, double time = 0.0);

  // Advances exactly 1 ms with a new set-point. No allocation.
  void step(const Setpoint& setpoint);
  // Advances exactly 1 ms with none (the link to whoever sends set-points is down): the stack flies the
  // last one it got until the supervisor's watchdog holds it, then lands it.
  void step_without_setpoint();
  // The same step in three parts, so that a fleet's physics can be stepped together
  // (vehicle/quadcopter_batch.hpp): begin_step does all that step() does before the physics and says
  // whether the physics runs now (not for a landed vehicle, whose step is then complete); if so the
  // physics runs, by step_physics() or, where physics_substeps() is 1, as one RK4 step of physics()
  // by step_seconds with rotor_command(); then end_step(). begin_step + the physics + end_step is
  // exactly step().
  // With `mix_later`, begin_step leaves the mixer to the caller, so that a fleet's mixers can run together
  // too (vehicle/mixer_batch.hpp): where the control loop ran in this step, pending_wrench() is then its
  // request, which the caller mixes into mix_output() (as quadcopter().mixer().mix would) before the
  // physics; where it did not, pending_wrench() is null. The same step, to the last bit.
  bool begin_step(const Setpoint& setpoint, bool mix_later = false);
  bool begin_step_without_setpoint(bool mix_later = false);
  const vehicle::Wrench* pending_wrench() const { return mix_pending_ ? &pending_wrench_ : nullptr; }
  vehicle::MixerOutput& mix_output() { return mix_; }
  void step_physics();
  void end_step();
  vehicle::Quadcopter& physics() { return quad_; }
  const vehicle::RotorVector& rotor_command() const { return mix_.rotor_speed; }
  int physics_substeps() const { return physics_substeps_; }
  // The on-board supervisor (watchdog, tumble detection, saturation). What it decides is carried out
  // here: a hold, a landing (mode landing), or cut motors (mode disarmed).
  const Supervisor& supervisor() const { return supervisor_; }

  VehicleState state() const;
  // The position and velocity the position loop flies on from now: a measurement (vehicle/sensor.hpp)
  // instead of the true state. Without one it flies on the true state.
  void set_measurement(const Vec3& position, const Vec3& velocity) {
    measured_position_ = position;
    measured_velocity_ = velocity;
    measured_ = true;
  }
  // The air around the vehicle (vehicle/wind.hpp), for its drag.
  void set_air_velocity(const Vec3& air) { quad_.set_air_velocity(air); }
  // A rotor fault (vehicle/quadcopter.hpp).
  void set_rotor_efficiency(const vehicle::RotorVector& efficiency) { quad_.set_rotor_efficiency(efficiency); }
  double time() const { return static_cast<double>(steps_) * step_seconds + time_origin_; }

  // Lands where the vehicle is now: holds x, y, descends at landing_speed to `ground_z`, stops motors.
  void land(double ground_z = 0.0);
  // Stops the motors at once (the vehicle falls to `ground_z`).
  void disarm(double ground_z = 0.0);
  FlightMode mode() const { return mode_; }

  FlightLimits limits() const;

  const vehicle::Quadcopter& quadcopter() const { return quad_; }
  const vehicle::QuadcopterParams& params() const { return quad_.params(); }
  const AttitudeTarget& attitude_target() const { return attitude_target_; }
  const vehicle::MixerOutput& last_mix() const { return mix_; }

 private:
  void control_step(const Setpoint& setpoint);
  void advance(const Setpoint& setpoint, bool received);
  bool begin(const Setpoint& setpoint, bool received, bool mix_later);
  void supervise(bool received);

  ControlGains gains_;
  int physics_substeps_ = 1;
  vehicle::Quadcopter quad_;
  PositionController position_;
  AttitudeController attitude_;
  AttitudeTarget attitude_target_;
  vehicle::MixerOutput mix_;
  bool mix_later_ = false;    // this step's: the caller mixes
  bool mix_pending_ = false;  // this step's control loop ran and left pending_wrench_ to the caller
  vehicle::Wrench pending_wrench_ = vehicle::Wrench::Zero();
  Vec3 torque_ = Vec3::Zero();
  std::int64_t steps_ = 0;
  double time_origin_ = 0.0;
  FlightMode mode_ = FlightMode::flying;
  double ground_z_ = 0.0;
  Vec3 landing_point_ = Vec3::Zero();
  double landing_start_z_ = 0.0;
  std::int64_t landing_start_step_ = 0;
  Supervisor supervisor_;
  Setpoint last_setpoint_;
  bool holding_ = false;
  Setpoint hold_setpoint_;
  bool measured_ = false;
  Vec3 measured_position_ = Vec3::Zero(), measured_velocity_ = Vec3::Zero();
};

}  // namespace ef::control
