// The avoidance settings from a scenario (see avoidance_config.hpp).
#include "individual/avoidance/avoidance_config.hpp"

#include <algorithm>
#include <cassert>

namespace ef::avoidance {

AvoidanceConfig avoidance_config(const VehicleConfig& vehicle) {
  AvoidanceConfig config;
  config.separation = vehicle.separation;
  config.max_speed = vehicle.max_speed;
  config.pass_distance = vehicle.separation + config.margin + 0.04;
  config.pass_range = 2.0 * vehicle.separation;
  config.pass_full_range = 0.6 * vehicle.separation;
  config.max_pass_offset = 0.5 * vehicle.separation + 0.03;
  config.pass_speed = std::min(vehicle.min_speed, vehicle.max_speed);
  config.right_hand_range = 2.0 * vehicle.separation;
  return config;
}

void assert_valid([[maybe_unused]] const AvoidanceConfig& config) {
  assert(config.separation > 0.0 && config.margin >= 0.0 && config.barrier_gain > 0.0);
  assert(config.wall_clearance >= 0.0 && config.wall_gain > 0.0);
  assert(config.max_speed > 0.0 && config.right_hand_range >= 0.0);
  assert(config.pass_distance <= 0.0 ||
         (config.pass_range > config.pass_full_range && config.pass_full_range >= 0.0 && config.pass_speed > 0.0 &&
          config.pass_brake_range > 0.0 && config.max_pass_offset >= 0.0));
  assert(config.vertical_share >= 0.0 && config.vertical_share < 1.0);
}

}  // namespace ef::avoidance
