// Position PID with velocity and acceleration feed-forward, tilt limit and thrust limits (paper III-C-1).
#include "individual/control/position_controller.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace ef::control {

PositionController::PositionController(const PositionGains& gains, double mass, double gravity, double max_thrust)
    : gains_(gains),
      mass_(mass),
      gravity_(gravity),
      max_thrust_(max_thrust),
      x_(gains.horizontal),
      y_(gains.horizontal),
      z_(gains.vertical) {}

void PositionController::reset() {
  x_.reset();
  y_.reset();
  z_.reset();
  acceleration_.setZero();
  tilt_limited_ = false;
  thrust_high_ = false;
  thrust_low_ = false;
}

AttitudeTarget PositionController::update(const Setpoint& sp, const Vec3& position, const Vec3& velocity,
                                          const Eigen::Matrix3d& attitude, double dt, bool thrust_saturated_high,
                                          bool thrust_saturated_low) {
  if (sp.velocity_command) {
    // A safety filter's velocity command: the horizontal integrators' trim of an earlier position error
    // would add up to integral_limit / kd of velocity that the filter does not see.
    x_.reset();
    y_.reset();
  }
  const Vec3 e_p = sp.position - position;
  const Vec3 e_v = sp.velocity - velocity;
  // PID on position, the D term on the velocity error (the follower supplies the velocity set-point),
  // plus the acceleration feed-forward. The horizontal integrators hold while the tilt is limited.
  const bool aw = gains_.anti_windup;
  const bool tilt_hold = aw && tilt_limited_;
  const bool z_high = aw && (thrust_high_ || thrust_saturated_high);
  const bool z_low = aw && (thrust_low_ || thrust_saturated_low);
  Vec3 a = sp.acceleration;
  a.x() += x_.update(e_p.x(), position.x(), e_v.x(), dt, tilt_hold, tilt_hold);
  a.y() += y_.update(e_p.y(), position.y(), e_v.y(), dt, tilt_hold, tilt_hold);
  a.z() += z_.update(e_p.z(), position.z(), e_v.z(), dt, z_high, z_low);

  // Small-angle mapping (high-gain attitude loop): R e_z ~ (theta c_psi + phi s_psi, theta s_psi - phi c_psi, 1)
  // so a_x = g (theta c_psi + phi s_psi), a_y = g (theta s_psi - phi c_psi).
  const double c = std::cos(sp.yaw), s = std::sin(sp.yaw);
  double pitch = (a.x() * c + a.y() * s) / gravity_;
  double roll = (a.x() * s - a.y() * c) / gravity_;
  const double tilt = std::hypot(roll, pitch);
  tilt_limited_ = tilt > gains_.max_tilt;
  if (tilt_limited_) {
    const double scale = gains_.max_tilt / tilt;
    roll *= scale;
    pitch *= scale;
    a.x() = gravity_ * (pitch * c + roll * s);
    a.y() = gravity_ * (pitch * s - roll * c);
  }

  // Collective thrust along the body z axis, compensated for the present tilt (R(2,2) = c_phi c_theta).
  const double cos_tilt = std::max(attitude(2, 2), 0.5);
  const double hover = mass_ * gravity_;
  const double lo = gains_.min_thrust_fraction * hover;
  const double hi = gains_.max_thrust_fraction * max_thrust_;
  const double thrust_request = mass_ * (gravity_ + a.z()) / cos_tilt;
  const double thrust = std::clamp(thrust_request, lo, hi);
  thrust_high_ = thrust_request > hi;
  thrust_low_ = thrust_request < lo;
  a.z() = thrust * cos_tilt / mass_ - gravity_;
  acceleration_ = a;

  AttitudeTarget t;
  t.roll = roll;
  t.pitch = pitch;
  t.yaw = sp.yaw;
  t.thrust = thrust;
  assert(std::isfinite(t.roll) && std::isfinite(t.pitch) && std::isfinite(t.thrust));
  return t;
}

}  // namespace ef::control
