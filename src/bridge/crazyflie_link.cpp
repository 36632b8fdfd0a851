// One Crazyflie behind Crazyswarm2's server (crazyflie_link.hpp).
#include "bridge/crazyflie_link.hpp"

#include "bridge/topics.hpp"

namespace ef::bridge {

CrazyflieLink::CrazyflieLink(const Participant& participant, const std::string& cf)
    : cf_(cf),
      command_(participant, &crazyflie_interfaces_msg_dds__FullState__desc, cmd_full_state_topic(cf), QosProfile::ros_default),
      pose_(participant, &geometry_msgs_msg_dds__PoseStamped__desc, pose_topic(cf), QosProfile::sensor_data) {}

std::optional<PoseSample> CrazyflieLink::latest() {
  std::optional<PoseSample> newest;
  pose_.take([&](const PoseStampedMsg& msg) {
    const auto p = pose_of(msg);
    if (!p) {
      ++malformed_;
      return;
    }
    if (!newest || p->stamp >= newest->stamp) newest = p;
    heard_ = std::chrono::steady_clock::now();
  });
  return newest;
}

std::optional<PoseSample> CrazyflieLink::first_pose(std::chrono::nanoseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (auto p = latest()) return p;
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return std::nullopt;
    pose_.wait(std::min<std::chrono::nanoseconds>(deadline - now, std::chrono::milliseconds(50)));
  }
}

void CrazyflieLink::send(const Setpoint& setpoint, double stamp) {
  command_.write(full_state_msg(setpoint, stamp));
  ++sent_;
}

}  // namespace ef::bridge
