// The barrier's model of what a set-point makes the vehicle fly (neighbourhood.hpp, commanded_velocity),
// and the neighbours it leaves out (barrier.cpp), each against the closed form of the pair's condition.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "barrier_only.hpp"
#include "individual/avoidance/neighbourhood.hpp"
#include "individual/avoidance/safety_filter.hpp"
#include "individual/control/flight_stack.hpp"

namespace ef::avoidance {
namespace {

using testing::barrier_only;

// The position loop is a = a_sp + k_p (p_sp - p) + k_d (v_sp - v): it steers the velocity towards
// v_sp + (k_p / k_d)(p_sp - p) + a_sp / k_d. The model's gains are the flight stack's.
TEST(CommandModel, HasTheFlightStacksGains) {
  const control::ControlGains gains = control::default_gains();
  const AvoidanceConfig config;
  EXPECT_DOUBLE_EQ(config.position_gain, gains.position.horizontal.kp / gains.position.horizontal.kd);
  EXPECT_DOUBLE_EQ(config.acceleration_gain, 1.0 / gains.position.horizontal.kd);
  VehicleState state;
  state.position = Vec3(1.0, 2.0, 1.0);
  Setpoint sp;
  sp.position = Vec3(1.1, 2.0, 0.9);
  sp.velocity = Vec3(0.2, -0.1, 0.0);
  sp.acceleration = Vec3(0.6, 1.2, -0.3);
  const Vec3 v = commanded_velocity(config, state, sp);
  const double kp = gains.position.horizontal.kp, kd = gains.position.horizontal.kd;
  EXPECT_NEAR(v.x(), 0.2 + kp / kd * 0.1 + 0.6 / kd, 1e-12);
  EXPECT_NEAR(v.y(), -0.1 + 1.2 / kd, 1e-12);
  EXPECT_NEAR(v.z(), kp / kd * -0.1 - 0.3 / kd, 1e-12);
}

// Vehicle 0 hovers at its set-point, whose feed-forward acceleration (the follower starting along its
// path) points at vehicle 1, just beyond the safety distance. The flight stack would turn 3 m/s^2 into
// 0.5 m/s towards it: the barrier must see that motion and hold it to gamma h (vehicle 1 holds still, so
// vehicle 0 answers for all of the pair's condition).
TEST(CommandModel, CountsTheFeedForwardAcceleration) {
  const AvoidanceConfig config = barrier_only();
  const double gamma = config.barrier_gain, h = 0.03;
  std::vector<VehicleState> states(2);
  states[0].position = Vec3(0.0, 0.0, 1.0);
  states[1].position = Vec3(config.safety_distance() + h, 0.0, 1.0);
  std::vector<Setpoint> sp(2);
  sp[0].position = states[0].position;
  sp[0].acceleration = Vec3(3.0, 0.0, 0.0);
  sp[1].position = states[1].position;
  ASSERT_NEAR(commanded_velocity(config, states[0], sp[0]).x(), 3.0 * config.acceleration_gain, 1e-12);
  SafetyFilter(config).filter(states, sp);
  EXPECT_NEAR(commanded_velocity(config, states[0], sp[0]).x(), gamma * h, 1e-9);
  EXPECT_NEAR(sp[0].acceleration.norm(), 0.0, 1e-12);  // a velocity command: nothing hidden in it
}

// Vehicle 1, passive, is inside the safety distance below vehicle 0 (-y) and closing: vehicle 0 must move
// away (+y) at more than 0.6 m/s. Vehicle 0 wants to hover, so every pair that could only bind at more than
// twice its wanted speed is left out, vehicle 2 (0.59 m away up and to the right) among them; the push
// takes vehicle 0 towards it, so it must be counted again: the answer meets both pairs' conditions.
TEST(CommandModel, CountsTheNeighboursAPushMeets) {
  const AvoidanceConfig config = barrier_only();
  const double gamma = config.barrier_gain;
  std::vector<VehicleState> states(3);
  states[0].position = Vec3(0.0, 0.0, 1.0);
  states[1].position = Vec3(0.0, -0.45, 1.0);
  states[1].velocity = Vec3(0.0, 0.5, 0.0);
  const double r = 0.59 / std::sqrt(2.0);
  states[2].position = Vec3(r, r, 1.0);
  std::vector<Setpoint> sp(3);
  for (std::size_t k = 0; k < 3; ++k) sp[k].position = states[k].position;
  const std::vector<std::uint8_t> passive = {0, 1, 0};
  SafetyFilter(config).filter(states, sp, passive);
  const Vec3 v = commanded_velocity(config, states[0], sp[0]);
  // Against the passive vehicle 1: all of dh/dt >= -gamma h, its motion towards vehicle 0 included.
  const Vec3 n1 = (states[0].position - states[1].position).normalized();
  const double h1 = 0.45 - config.safety_distance();
  EXPECT_GE(n1.dot(v), -gamma * h1 + n1.dot(states[1].velocity) - 1e-9);
  // Against vehicle 2 (at rest, no command: no credit): its half.
  const Vec3 n2 = (states[0].position - states[2].position).normalized();
  const double h2 = 0.59 - config.safety_distance();
  EXPECT_GE(n2.dot(v), -0.5 * gamma * h2 - 1e-9) << "vehicle 0 commanded " << v.transpose();
}

}  // namespace
}  // namespace ef::avoidance
