// The control cascade's timing (Crazyflie firmware: 1 kHz loop, attitude/rate at 500 Hz, position at
// 100 Hz) around the quadcopter model, plus landing and disarming.
#include "individual/control/flight_stack.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace ef::control {

namespace {
constexpr double pi = 3.14159265358979323846;
}

// Design (crazyflie2, motor lag t_m = 0.07 s). Rate loop: the plant from angular-acceleration request to
// rate is 1 / (s (t_m s + 1)), so with P gain kp and a D gain kd on the measured rate the closed loop is
// t_m s^2 + (1 + kd) s + kp: kp = 100, kd = 2.7 give omega_n = 38 rad/s, zeta = 0.7. The attitude loop
// (P 10/s) sits a factor ~4 below, the position loop (omega_n ~ 3 rad/s) a factor ~3 below that. The
// firmware's own gains (anchors.md: attitude kp 6 ki 3, rate kp 250 ki 500 kd 2.5) are in PWM units;
// these are their SI counterparts, raised where the 1 m/s tracking use needs a tighter position loop.
ControlGains default_gains() { return default_gains(vehicle::crazyflie2()); }

ControlGains default_gains(const vehicle::QuadcopterParams& params) {
  ControlGains g;
  g.position.horizontal = {.kp = 12.0, .ki = 1.0, .kd = 6.0, .integral_limit = 1.0, .integration_band = 0.1};
  g.position.vertical = {.kp = 12.0, .ki = 2.0, .kd = 7.0, .integral_limit = 2.0, .integration_band = 0.1};
  g.position.max_tilt = 20.0 * pi / 180.0;  // the firmware's velocity-loop clamp
  g.position.min_thrust_fraction = 0.2;
  g.position.max_thrust_fraction = 0.9;
  g.attitude.roll_pitch = {.kp = 10.0, .ki = 2.0, .kd = 0.0, .integral_limit = 0.5};
  g.attitude.yaw = {.kp = 4.0, .ki = 0.5, .kd = 0.0, .integral_limit = 0.3};
  // t_m s^2 + (1 + kd) s + kp with zeta = 0.7: kd = 2 zeta sqrt(kp t_m) - 1 (none needed without lag:
  // a derivative gain above 1 on a sampled rate with no lag would itself be unstable).
  const double tm = params.motor_time_constant;
  const double rate_kp = 100.0, yaw_rate_kp = 30.0;
  const double rate_kd = std::max(0.0, 1.4 * std::sqrt(rate_kp * tm) - 1.0);
  const double yaw_rate_kd = std::max(0.0, 1.0 * std::sqrt(yaw_rate_kp * tm) - 1.0);
  g.attitude.roll_pitch_rate = {.kp = rate_kp, .ki = 50.0, .kd = rate_kd, .integral_limit = 20.0};
  g.attitude.yaw_rate = {.kp = yaw_rate_kp, .ki = 10.0, .kd = yaw_rate_kd, .integral_limit = 10.0};
  g.attitude.max_roll_pitch_rate = 6.0;
  g.attitude.max_yaw_rate = 3.0;
  return g;
}

double FlightLimits::braking_distance(double speed) const {
  const double v = std::abs(speed);
  return v * response_time + v * v / (2.0 * max_horizontal_acceleration);
}

FlightStack::FlightStack(const vehicle::QuadcopterParams& params) : FlightStack(params, default_gains(params)) {}

FlightStack::FlightStack(const vehicle::QuadcopterParams& params, const ControlGains& gains, int physics_substeps)
    : gains_(gains),
      physics_substeps_(physics_substeps),
      quad_(params),
      position_(gains.position, params.mass, params.gravity, params.max_thrust()),
      attitude_(gains.attitude, params.inertia) {
  assert(physics_substeps_ >= 1);
  reset_hover(Vec3::Zero());
}

void FlightStack::reset_hover(const Vec3& position, double yaw, double time) {
  quad_.reset_hover(position, yaw);
  position_.reset();
  attitude_.reset();
  attitude_target_ = AttitudeTarget{};
  attitude_target_.yaw = yaw;
  attitude_target_.thrust = params().mass * params().gravity;
  mix_ = vehicle::MixerOutput{};
  mix_.rotor_speed = quad_.rotor_speed();
  mix_.achieved = quad_.wrench();
  torque_.setZero();
  steps_ = 0;
  time_origin_ = time;
  mode_ = FlightMode::flying;
  supervisor_.reset();
  holding_ = false;
  last_setpoint_ = Setpoint{};
  last_setpoint_.position = position;
  last_setpoint_.yaw = yaw;
}

void FlightStack::land(double ground_z) {
  if (mode_ != FlightMode::flying) return;
  mode_ = FlightMode::landing;
  ground_z_ = ground_z;
  landing_point_ = quad_.position();
  landing_start_z_ = landing_point_.z();
  landing_start_step_ = steps_;
}

void FlightStack::disarm(double ground_z) {
  if (mode_ == FlightMode::landed) return;
  mode_ = FlightMode::disarmed;
  ground_z_ = ground_z;
  mix_.rotor_speed.setZero();
}

void FlightStack::control_step(const Setpoint& setpoint) {
  if (steps_ % attitude_period != 0) return;  // position_period is a multiple of attitude_period
  const Eigen::Matrix3d r = quad_.attitude();
  if (steps_ % position_period == 0) {
    const bool high = mix_.thrust_limited && mix_.achieved[0] < attitude_target_.thrust;
    const bool low = mix_.thrust_limited && mix_.achieved[0] > attitude_target_.thrust;
    attitude_target_ = position_.update(setpoint, measured_ ? measured_position_ : quad_.position(),
                                        measured_ ? measured_velocity_ : quad_.velocity(), r,
                                        position_period * step_seconds, high, low);
  }
  torque_ = attitude_.update(attitude_target_, r, quad_.body_rates(), attitude_period * step_seconds,
                             mix_.torque_limited);
  vehicle::Wrench u;
  u << attitude_target_.thrust, torque_;
  if (mix_later_) {
    pending_wrench_ = u;
    mix_pending_ = true;
  } else {
    mix_ = quad_.mixer().mix(u);
  }
}

void FlightStack::step(const Setpoint& setpoint) {
  last_setpoint_ = setpoint;
  advance(setpoint, true);
}

void FlightStack::step_without_setpoint() { advance(last_setpoint_, false); }

void FlightStack::supervise(bool received) {
  if (mode_ != FlightMode::flying && mode_ != FlightMode::landing) return;
  // Saturated: the position loop asked for more collective thrust than its limit, or the mixer could
  // not give what it asked.
  const bool saturated = position_.thrust_limited_high() ||
                         (mix_.thrust_limited && mix_.achieved[0] < attitude_target_.thrust);
  const Eigen::Quaterniond q = quad_.quaternion();
  const double cos_tilt = 1.0 - 2.0 * (q.x() * q.x() + q.y() * q.y());  // R(2, 2)
  switch (supervisor_.check(step_seconds, received, cos_tilt, saturated)) {
    case SupervisorVerdict::cut:
      disarm(ground_z_);
      break;
    case SupervisorVerdict::landing:
      land(ground_z_);
      break;
    case SupervisorVerdict::holding:
      if (!holding_) {
        holding_ = true;
        hold_setpoint_ = Setpoint{};
        hold_setpoint_.position = measured_ ? measured_position_ : quad_.position();
        hold_setpoint_.yaw = last_setpoint_.yaw;
      }
      break;
    case SupervisorVerdict::nominal:
      holding_ = false;
      break;
  }
}

bool FlightStack::begin_step(const Setpoint& setpoint, bool mix_later) {
  last_setpoint_ = setpoint;
  return begin(setpoint, true, mix_later);
}

bool FlightStack::begin_step_without_setpoint(bool mix_later) { return begin(last_setpoint_, false, mix_later); }

void FlightStack::step_physics() {
  const double h = step_seconds / physics_substeps_;
  for (int k = 0; k < physics_substeps_; ++k) quad_.step(mix_.rotor_speed, h);
}

void FlightStack::advance(const Setpoint& given, bool received) {
  if (!begin(given, received, false)) return;
  step_physics();
  end_step();
}

bool FlightStack::begin(const Setpoint& given, bool received, bool mix_later) {
  mix_later_ = mix_later;
  mix_pending_ = false;
  supervise(received);
  const Setpoint& setpoint = holding_ && mode_ == FlightMode::flying ? hold_setpoint_ : given;
  switch (mode_) {
    case FlightMode::landed:
      ++steps_;
      return false;
    case FlightMode::disarmed:
      break;
    case FlightMode::landing: {
      const double elapsed = static_cast<double>(steps_ - landing_start_step_) * step_seconds;
      const double z_ref = std::max(ground_z_, landing_start_z_ - landing_speed * elapsed);
      Setpoint sp;
      sp.position = Vec3(landing_point_.x(), landing_point_.y(), z_ref);
      sp.velocity = Vec3(0, 0, z_ref > ground_z_ ? -landing_speed : 0.0);
      sp.yaw = setpoint.yaw;
      control_step(sp);
      break;
    }
    case FlightMode::flying:
      control_step(setpoint);
      break;
  }
  return true;
}

void FlightStack::end_step() {
  ++steps_;

  // Touch-down: a landing vehicle within 2 cm of the ground, or a disarmed one reaching it, stops there.
  const bool near_ground = quad_.position().z() <= ground_z_ + (mode_ == FlightMode::landing ? 0.02 : 0.0);
  if ((mode_ == FlightMode::landing || mode_ == FlightMode::disarmed) && near_ground) {
    Vec3 p = quad_.position();
    p.z() = ground_z_;
    const double yaw = vehicle::euler_zyx(quad_.attitude()).yaw;
    quad_.reset(p, Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix(), vehicle::RotorVector::Zero());
    mix_.rotor_speed.setZero();
    mode_ = FlightMode::landed;
  }
}

VehicleState FlightStack::state() const { return quad_.vehicle_state(time()); }

FlightLimits FlightStack::limits() const {
  FlightLimits l;
  const auto& p = params();
  const double g = p.gravity;
  const double hi = gains_.position.max_thrust_fraction * p.max_thrust();
  const double lo = gains_.position.min_thrust_fraction * p.mass * g;
  l.max_tilt = gains_.position.max_tilt;
  const double level = g * std::tan(l.max_tilt);
  const double thrust_bound = std::sqrt(std::max(0.0, (hi / p.mass) * (hi / p.mass) - g * g));
  l.max_horizontal_acceleration = std::min(level, thrust_bound);
  l.max_climb_acceleration = hi / p.mass - g;
  l.max_descent_acceleration = g - lo / p.mass;
  // Lag from a new set-point to full deceleration: the attitude loop's time constant plus the motor lag,
  // with a factor 2 margin (checked against a simulated stop in tests/control).
  l.response_time = 2.0 * (1.0 / gains_.attitude.roll_pitch.kp + p.motor_time_constant);
  return l;
}

}  // namespace ef::control
