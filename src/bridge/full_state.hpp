// Crazyswarm2's messages (idl/crazyflie_interfaces/msg/FullState.idl, and its poses as ROS 2 PoseStamped)
// to and from the blocks' value types. Crazyswarm2's server reads /<cf>/cmd_full_state and hands the
// Crazyflie position, velocity, acceleration, attitude and body rates (its cmd_full_state callback); it
// publishes the Crazyflie's estimate on /<cf>/pose in the frame "world" (ENU, metres), which is the
// mission's flight frame.
#pragma once

#include <optional>
#include <string>

#include "bridge/messages.hpp"
#include "core/messages.hpp"
#include "crazyflie_interfaces/msg/FullState.h"

namespace ef::bridge {

using FullStateMsg = crazyflie_interfaces_msg_dds__FullState_;

inline std::string cmd_full_state_topic(const std::string& cf) { return "rt/" + cf + "/cmd_full_state"; }

// A set-point as a FullState stamped `stamp` (s): the position, the velocity, the acceleration as the
// feed-forward, the attitude of the set-point's yaw (level: the Crazyflie's controller tilts for the
// acceleration itself), no body rates.
FullStateMsg full_state_msg(const Setpoint& setpoint, double stamp);
// The set-point a FullState carries (what a Crazyflie would fly); nullopt for a malformed one (a number
// that is not finite, an orientation that is no rotation).
std::optional<Setpoint> setpoint_of(const FullStateMsg& msg);

// A pose measurement: position, attitude (body to world) and its stamp (s).
struct PoseSample {
  Vec3 position = Vec3::Zero();
  Eigen::Matrix3d attitude = Eigen::Matrix3d::Identity();
  double stamp = 0.0;
};
// nullopt for a malformed pose (a number not finite, a quaternion far from unit length).
std::optional<PoseSample> pose_of(const PoseStampedMsg& msg);

}  // namespace ef::bridge
