// One Crazyflie behind Crazyswarm2's server, as a UAV process sees it (`eventfleet uav --backend
// crazyswarm2`): it streams the full-state set-points to /<cf>/cmd_full_state (crazyflie_interfaces/
// FullState, ROS 2's default QoS, which Crazyswarm2's subscription matches) and reads the Crazyflie's pose
// from /<cf>/pose (geometry_msgs/PoseStamped, sensor-data QoS: it matches a reliable publisher too).
// A malformed pose is dropped and counted, never flown on.
#pragma once

#include <chrono>
#include <optional>
#include <string>

#include "bridge/dds.hpp"
#include "bridge/full_state.hpp"

namespace ef::bridge {

class CrazyflieLink {
 public:
  CrazyflieLink(const Participant& participant, const std::string& cf);

  const std::string& name() const { return cf_; }
  // Takes every pose waiting and returns the newest by stamp (none waiting: nullopt). `heard()` is when
  // (steady clock) the last valid one was taken.
  std::optional<PoseSample> latest();
  // Waits up to `timeout` for a first valid pose.
  std::optional<PoseSample> first_pose(std::chrono::nanoseconds timeout);
  std::chrono::steady_clock::time_point heard() const { return heard_; }
  int malformed() const { return malformed_; }

  // Sends a set-point stamped `stamp` (s).
  void send(const Setpoint& setpoint, double stamp);
  int sent() const { return sent_; }

 private:
  std::string cf_;
  Writer<FullStateMsg> command_;
  Reader<PoseStampedMsg> pose_;
  std::chrono::steady_clock::time_point heard_{};
  int malformed_ = 0, sent_ = 0;
};

}  // namespace ef::bridge
