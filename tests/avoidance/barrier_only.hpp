// The avoidance settings for tests of layer 2 alone (tests/avoidance/): no passing layer and no deadlock
// breakers, so that the pair's barrier condition is the only thing that acts.
#pragma once

#include "individual/avoidance/avoidance_config.hpp"

namespace ef::avoidance::testing {

inline AvoidanceConfig barrier_only() {
  AvoidanceConfig config;
  config.pass_distance = 0.0;
  config.right_hand_angle = 0.0;
  config.unblock_climb_speed = 0.0;
  return config;
}

}  // namespace ef::avoidance::testing
