// The closed loop (position PID, attitude/rate PID, quadcopter) against closed forms, the published
// limits, and the behaviours the mission relies on (hover, tracking, anti-windup, landing).
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "individual/control/flight_stack.hpp"
#include "individual/control/pid.hpp"
#include "vehicle/quadcopter_params.hpp"
#include "vehicle/rotation.hpp"

namespace ef::control {
namespace {

constexpr double pi = 3.14159265358979323846;

Setpoint hold(const Vec3& p, double yaw = 0.0) {
  Setpoint sp;
  sp.position = p;
  sp.yaw = yaw;
  return sp;
}

double tilt_of(const Eigen::Matrix3d& r) { return std::acos(std::clamp(r(2, 2), -1.0, 1.0)); }

TEST(Pid, ConditionalIntegrationHoldsOnlyTowardsTheSaturatedSide) {
  PidAxis pid({.kp = 0.0, .ki = 1.0, .kd = 0.0, .integral_limit = 0.0});
  for (int k = 0; k < 10; ++k) pid.update(1.0, 0.0, 0.0, 0.1, /*high=*/true, false);
  EXPECT_EQ(pid.integral_term(), 0.0);
  for (int k = 0; k < 10; ++k) pid.update(-1.0, 0.0, 0.0, 0.1, /*high=*/true, false);
  EXPECT_NEAR(pid.integral_term(), -1.0, 1e-12);  // unwinding is allowed
  PidAxis clamped({.kp = 0.0, .ki = 2.0, .kd = 0.0, .integral_limit = 0.5});
  for (int k = 0; k < 100; ++k) clamped.update(1.0, 0.0, 0.0, 0.1);
  EXPECT_NEAR(clamped.integral_term(), 0.5, 1e-12);
}

// A safety filter's velocity command (position = the vehicle's own, velocity_command set) is flown by the
// velocity loop alone. Wind the horizontal integrator up first: a reference moving at 0.15 m/s with no
// velocity feed-forward leaves a steady 0.075 m lag (inside the integration band), which the integrator
// takes over. Then command a stop: with the flag the vehicle stops; without it (the same set-points), the
// wound-up integrator's bias, up to integral_limit / kd, keeps it moving.
double speed_after_stop(bool flag) {
  FlightStack fs(vehicle::crazyflie2());
  fs.reset_hover(Vec3(0.0, 0.0, 1.0));
  for (int k = 0; k < 15000; ++k) fs.step(hold(Vec3(0.15 * 0.001 * k, 0.0, 1.0)));
  EXPECT_GT(fs.state().velocity.x(), 0.14);
  for (int k = 0; k < 2000; ++k) {
    Setpoint sp;
    sp.position = fs.state().position;
    sp.velocity_command = flag;
    fs.step(sp);
  }
  return fs.state().velocity.norm();
}

TEST(FlightStack, AVelocityCommandIsFlownWithoutThePositionIntegrators) {
  EXPECT_LT(speed_after_stop(true), 0.01);
  EXPECT_GT(speed_after_stop(false), 0.05);  // the bias the flag removes
}

TEST(FlightStack, ClosedLoopHoverHoldsPositionAndHoverRotorSpeed) {
  const auto p = vehicle::crazyflie2();
  FlightStack fs(p);
  const Vec3 target(1.0, 2.0, 1.5);
  fs.reset_hover(target, 0.3);
  for (int k = 0; k < 10000; ++k) fs.step(hold(target, 0.3));
  EXPECT_NEAR(fs.time(), 10.0, 1e-12);
  EXPECT_LT((fs.state().position - target).norm(), 1e-3);
  const double hover = std::sqrt(p.mass * p.gravity / (4 * p.thrust_coefficient));  // sqrt(m g / (4 b))
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(fs.quadcopter().rotor_speed()[i], hover, 1e-3 * hover);
}

TEST(FlightStack, LoopsRunAtTheirRates) {
  // A set-point that moves every step, small enough that no output saturates: each run of a loop then
  // changes its output, and an output that changes only on its loop's steps counts the loop's runs.
  FlightStack fs(vehicle::crazyflie2());
  fs.reset_hover(Vec3(0, 0, 1));
  AttitudeTarget last = fs.attitude_target();
  vehicle::RotorVector last_command = fs.last_mix().rotor_speed;
  const int steps = static_cast<int>(std::lround(1.0 / FlightStack::step_seconds));  // one second
  int position_updates = 0, attitude_updates = 0;
  for (int k = 0; k < steps; ++k) {
    const double t = k * FlightStack::step_seconds;
    fs.step(hold(Vec3(0.05 * std::sin(2 * pi * t), 0.05 * std::cos(2 * pi * t), 1.0 + 0.02 * t)));
    const AttitudeTarget now = fs.attitude_target();
    const bool target_changed = now.roll != last.roll || now.pitch != last.pitch || now.thrust != last.thrust;
    const bool command_changed = fs.last_mix().rotor_speed != last_command;
    EXPECT_EQ(target_changed, k % FlightStack::position_period == 0) << "position loop, step " << k;
    EXPECT_EQ(command_changed, k % FlightStack::attitude_period == 0) << "attitude loop, step " << k;
    position_updates += target_changed;
    attitude_updates += command_changed;
    last = now;
    last_command = fs.last_mix().rotor_speed;
  }
  EXPECT_EQ(position_updates, 100);  // 100 Hz
  EXPECT_EQ(attitude_updates, 500);  // 500 Hz
}

// An analytic Lissajous reference at up to 1 m/s with its velocity and acceleration.
struct Lissajous {
  double ax = 1.2, ay = 0.8, fx = 0.5, fy = 1.0, z = 1.0;
  Setpoint at(double t) const {
    Setpoint sp;
    sp.position = Vec3(ax * std::sin(fx * t), ay * std::sin(fy * t), z);
    sp.velocity = Vec3(ax * fx * std::cos(fx * t), ay * fy * std::cos(fy * t), 0);
    sp.acceleration = Vec3(-ax * fx * fx * std::sin(fx * t), -ay * fy * fy * std::sin(fy * t), 0);
    return sp;
  }
};

double max_tracking_error(double motor_time_constant, bool feed_forward) {
  auto p = vehicle::crazyflie2();
  p.motor_time_constant = motor_time_constant;
  FlightStack fs(p, default_gains());  // gains designed for 0.07 s whatever the actual lag
  const Lissajous ref;
  fs.reset_hover(ref.at(0).position);
  double worst = 0.0;
  for (int k = 0; k < 4 * 6283; ++k) {  // one full period of the slower axis (4 pi s)
    Setpoint sp = ref.at(fs.time());
    if (!feed_forward) sp.acceleration.setZero();
    fs.step(sp);
    if (fs.time() > 3.0) worst = std::max(worst, (fs.state().position - ref.at(fs.time()).position).norm());
  }
  return worst;
}

TEST(FlightStack, TracksALissajousAtOneMetrePerSecondWithinFiveCentimetres) {
  // The reference's top speed is 1 m/s (x: 0.6 m/s, y: 0.8 m/s amplitudes in quadrature).
  // (errors measured after a 3 s start-up from rest, the reference already moving at t = 0)
  std::printf("max tracking error: %.4f m (t_m 0.07 s), %.4f m (t_m 0.15 s), %.4f m without acceleration "
              "feed-forward\n", max_tracking_error(0.07, true), max_tracking_error(0.15, true),
              max_tracking_error(0.07, false));
  EXPECT_LT(max_tracking_error(0.07, true), 0.05);
  // Robust over the identified range of motor time constants.
  EXPECT_LT(max_tracking_error(0.15, true), 0.05);
  // The acceleration feed-forward matters: without it the error is several times larger.
  EXPECT_GT(max_tracking_error(0.07, false), 2.0 * max_tracking_error(0.07, true));
}

TEST(FlightStack, RateLoopDesignStaysStableAcrossMotorLags) {
  for (const double tm : {0.0, 0.02, 0.07, 0.15}) {  // none to the identified upper end
    auto p = vehicle::crazyflie2();
    p.motor_time_constant = tm;
    FlightStack fs(p);
    fs.reset_hover(Vec3(0, 0, 1));
    double worst_tilt = 0.0;
    for (int k = 0; k < 4000; ++k) {
      fs.step(hold(Vec3(1, 0, 1)));
      worst_tilt = std::max(worst_tilt, tilt_of(fs.state().attitude));
    }
    EXPECT_LT((fs.state().position - Vec3(1, 0, 1)).norm(), 0.02) << "t_m " << tm;
    EXPECT_LT(worst_tilt, fs.limits().max_tilt + 5.0 * pi / 180.0) << "t_m " << tm;
  }
}

double climb_overshoot(bool anti_windup) {
  auto gains = default_gains();
  if (!anti_windup) {
    gains.position.anti_windup = false;
    gains.position.vertical.integration_band = 0.0;
    gains.position.vertical.integral_limit = 0.0;
  }
  FlightStack fs(vehicle::crazyflie2(), gains);
  fs.reset_hover(Vec3(0, 0, 1));
  const Setpoint sp = hold(Vec3(0, 0, 3));  // a 2 m step: the thrust saturates for most of the climb
  bool saturated = false;
  double top = 0.0;
  for (int k = 0; k < 8000; ++k) {
    fs.step(sp);
    const double hi = gains.position.max_thrust_fraction * fs.params().max_thrust();
    saturated = saturated || fs.attitude_target().thrust >= hi * (1 - 1e-12);
    top = std::max(top, fs.state().position.z());
  }
  EXPECT_TRUE(saturated);
  if (anti_windup) {
    EXPECT_NEAR(fs.state().position.z(), 3.0, 0.01);
  }
  return top - 3.0;
}

TEST(FlightStack, ThrustSaturationDoesNotWindUpTheIntegrator) {
  const double with = climb_overshoot(true);
  const double without = climb_overshoot(false);
  std::printf("climb overshoot: %.4f m with anti-windup, %.4f m without\n", with, without);
  EXPECT_LT(with, 0.03);
  EXPECT_GT(without, 2.0 * with + 0.02);  // the negative control: plain integration overshoots
}

TEST(FlightStack, TiltStaysWithinTheLimitOnALargeStep) {
  FlightStack fs(vehicle::crazyflie2());
  fs.reset_hover(Vec3(0, 0, 1));
  const double limit = fs.limits().max_tilt;
  double worst = 0.0;
  for (int k = 0; k < 6000; ++k) {
    fs.step(hold(Vec3(5, -3, 1)));
    worst = std::max(worst, tilt_of(fs.state().attitude));
  }
  EXPECT_GT(worst, 0.8 * limit);  // the limit was reached
  EXPECT_LT(worst, limit + 3.0 * pi / 180.0);
  EXPECT_LT((fs.state().position - Vec3(5, -3, 1)).norm(), 0.05);
}

TEST(FlightStack, StopsWithinThePublishedBrakingDistance) {
  FlightStack fs(vehicle::crazyflie2());
  fs.reset_hover(Vec3(0, 0, 1));
  // Cruise at 1 m/s along x until steady.
  Setpoint sp;
  for (int k = 0; k < 4000; ++k) {
    const double t = fs.time();
    sp.position = Vec3(std::max(0.0, t - 1.0), 0, 1);
    sp.velocity = Vec3(t < 1.0 ? 0.0 : 1.0, 0, 0);
    fs.step(sp);
  }
  ASSERT_NEAR(fs.state().velocity.x(), 1.0, 0.05);
  const Vec3 stop_at = fs.state().position;
  double furthest = 0.0;
  for (int k = 0; k < 4000; ++k) {
    fs.step(hold(stop_at));
    furthest = std::max(furthest, fs.state().position.x() - stop_at.x());
  }
  const FlightLimits limits = fs.limits();
  EXPECT_LE(furthest, limits.braking_distance(1.0));
  EXPECT_GT(furthest, 0.3 * limits.braking_distance(1.0));  // the bound is not vacuous
  EXPECT_NEAR(limits.max_horizontal_acceleration, 9.81 * std::tan(limits.max_tilt), 1e-9);
}

TEST(FlightStack, LandsWhereItIsAndStopsTheMotors) {
  FlightStack fs(vehicle::crazyflie2());
  fs.reset_hover(Vec3(0.4, -0.7, 1.2), 0.5);
  for (int k = 0; k < 500; ++k) fs.step(hold(Vec3(0.4, -0.7, 1.2), 0.5));
  fs.land(0.0);
  EXPECT_EQ(fs.mode(), FlightMode::landing);
  const double expected = 1.2 / FlightStack::landing_speed;
  int steps = 0;
  while (fs.mode() != FlightMode::landed && steps < 10000) {
    fs.step(hold(Vec3(3, 3, 3)));  // set-points are ignored while landing
    ++steps;
  }
  ASSERT_EQ(fs.mode(), FlightMode::landed);
  EXPECT_NEAR(steps * FlightStack::step_seconds, expected, 1.0);
  const VehicleState s = fs.state();
  EXPECT_LT((s.position.head<2>() - Eigen::Vector2d(0.4, -0.7)).norm(), 0.05);
  EXPECT_EQ(s.position.z(), 0.0);
  EXPECT_EQ(fs.quadcopter().rotor_speed().norm(), 0.0);
  for (int k = 0; k < 100; ++k) fs.step(hold(Vec3(3, 3, 3)));
  EXPECT_EQ(fs.state().position, s.position);  // landed: nothing moves, time still runs
  EXPECT_NEAR(fs.state().time, s.time + 0.1, 1e-9);
}

TEST(FlightStack, DisarmedVehicleFallsLikeAStoneAfterTheMotorsSpinDown) {
  const auto p = vehicle::crazyflie2();
  FlightStack fs(p);
  fs.reset_hover(Vec3(0, 0, 2));
  fs.disarm(0.0);
  int steps = 0;
  while (fs.mode() != FlightMode::landed && steps < 5000) {
    fs.step(hold(Vec3(0, 0, 2)));
    ++steps;
  }
  ASSERT_EQ(fs.mode(), FlightMode::landed);
  // No faster than free fall from 2 m (0.64 s), slower by the motors' spin-down.
  EXPECT_GT(steps * FlightStack::step_seconds, std::sqrt(2 * 2.0 / p.gravity));
  EXPECT_LT(steps * FlightStack::step_seconds, 2.0);
}

TEST(FlightStack, TurnsToTheYawSetPoint) {
  FlightStack fs(vehicle::crazyflie2());
  fs.reset_hover(Vec3(0, 0, 1), 3.0);
  for (int k = 0; k < 8000; ++k) fs.step(hold(Vec3(0, 0, 1), -3.0));  // the short way crosses +-pi
  const double yaw = vehicle::euler_zyx(fs.state().attitude).yaw;
  EXPECT_NEAR(vehicle::wrap_angle(yaw - (-3.0)), 0.0, 0.01);
  EXPECT_LT((fs.state().position - Vec3(0, 0, 1)).norm(), 0.02);
}

TEST(FlightStack, HalvingThePhysicsStepChangesAClosedLoopFlightByLessThanAMillimetre) {
  auto fly = [](int substeps) {
    FlightStack fs(vehicle::crazyflie2(), default_gains(), substeps);
    const Lissajous ref;
    fs.reset_hover(ref.at(0).position);
    for (int k = 0; k < 5000; ++k) fs.step(ref.at(fs.time()));
    return Vec3(fs.state().position);
  };
  EXPECT_LT((fly(1) - fly(2)).norm(), 1e-3);
}

}  // namespace
}  // namespace ef::control
