// The barrier's vertical way out (barrier.cpp): a vehicle held to less than half the progress it wants
// climbs (the lower id) past the neighbour that holds it, unless its reference holds still, the final
// approach into a slot or a target, where the climb would take it away from its goal.
#include <gtest/gtest.h>

#include <vector>

#include "individual/avoidance/neighbourhood.hpp"
#include "individual/avoidance/safety_filter.hpp"

namespace ef::avoidance {
namespace {

// Vehicle 0 wants 0.5 m/s straight at vehicle 1, which hovers 1 cm beyond the safety distance ahead:
// the barrier lets it close at gamma h = 0.014 m/s, under half of what it wants.
double climb(const Vec3& reference_offset, const Vec3& reference_velocity) {
  AvoidanceConfig config;
  config.pass_distance = 0.0;     // layer 1 off: the barrier alone
  config.right_hand_angle = 0.0;  // no turn: the way out is the only breaker
  std::vector<VehicleState> states(2);
  states[0].position = Vec3(0.0, 0.0, 1.0);
  states[1].position = Vec3(config.safety_distance() + 0.01, 0.0, 1.0);
  std::vector<Setpoint> sp(2);
  sp[0].position = states[0].position + reference_offset;
  sp[0].velocity = reference_velocity;
  sp[1].position = states[1].position;
  EXPECT_NEAR(commanded_velocity(config, states[0], sp[0]).x(), 0.5, 1e-12);
  SafetyFilter(config).filter(states, sp);
  const Vec3 v = commanded_velocity(config, states[0], sp[0]);
  EXPECT_LE(v.x(), config.barrier_gain * 0.01 + 1e-9);  // the pair's condition holds either way
  return v.z();
}

TEST(VerticalWayOut, ClimbsPastTheNeighbourWhileTheReferenceMoves) {
  EXPECT_GT(climb(Vec3::Zero(), Vec3(0.5, 0.0, 0.0)), 0.5);
}

TEST(VerticalWayOut, HoldsItsAltitudeWhileTheReferenceHoldsStill) {
  // The same wanted velocity from a reference 0.25 m ahead that no longer moves (v = (kp/kd) 0.25).
  EXPECT_NEAR(climb(Vec3(0.25, 0.0, 0.0), Vec3::Zero()), 0.0, 1e-9);
}

}  // namespace
}  // namespace ef::avoidance
