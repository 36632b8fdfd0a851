// The paper's position controller (III-C-1): a PID on the position error, run at 100 Hz, whose
// acceleration command becomes roll/pitch set-points through the small-angle mapping (valid under a
// high-gain attitude loop) and a collective thrust. It takes the follower's velocity set-point and an
// acceleration feed-forward, so that a moving reference is tracked without lag.
#pragma once

#include "core/messages.hpp"
#include "core/vec.hpp"
#include "individual/control/attitude_controller.hpp"
#include "individual/control/pid.hpp"

namespace ef::control {

struct PositionGains {
  PidGains horizontal;  // x and y: m error -> m/s^2 (kd acts on the velocity error)
  PidGains vertical;    // z
  double max_tilt = 0.0;                 // bound on the tilt set-point sqrt(phi^2 + theta^2) (rad)
  double min_thrust_fraction = 0.0;      // of the hover thrust: keeps the rotors turning in a descent
  double max_thrust_fraction = 0.0;      // of the largest thrust 4 b omega_max^2: headroom for torque
  bool anti_windup = true;               // conditional integration; off only to show what it prevents
};

class PositionController {
 public:
  PositionController() = default;
  PositionController(const PositionGains& gains, double mass, double gravity, double max_thrust);

  void reset();

  // One 100 Hz update. `thrust_saturated_high/low`: the mixer clipped the collective thrust on the last
  // command (the vertical integrator then holds).
  AttitudeTarget update(const Setpoint& setpoint, const Vec3& position, const Vec3& velocity,
                        const Eigen::Matrix3d& attitude, double dt, bool thrust_saturated_high,
                        bool thrust_saturated_low);

  // The acceleration command of the last update, before and after the tilt limit (m/s^2).
  const Vec3& commanded_acceleration() const { return acceleration_; }
  bool tilt_limited() const { return tilt_limited_; }
  // The last update asked for more collective thrust than max_thrust_fraction allows.
  bool thrust_limited_high() const { return thrust_high_; }
  const PositionGains& gains() const { return gains_; }

 private:
  PositionGains gains_;
  double mass_ = 1.0;
  double gravity_ = 9.81;
  double max_thrust_ = 0.0;
  PidAxis x_, y_, z_;
  Vec3 acceleration_ = Vec3::Zero();
  bool tilt_limited_ = false;
  bool thrust_high_ = false;
  bool thrust_low_ = false;
};

}  // namespace ef::control
