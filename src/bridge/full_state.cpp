// Crazyswarm2's messages (full_state.hpp).
#include "bridge/full_state.hpp"

#include <cmath>

namespace ef::bridge {

namespace {
bool finite(const geometry_msgs_msg_dds__Vector3_& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool finite(const geometry_msgs_msg_dds__Point_& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// A unit quaternion's rotation; nullopt where it is not finite or its norm is off 1 by more than 1e-3 (a
// float32 round trip keeps it well within that).
std::optional<Eigen::Quaterniond> rotation(const geometry_msgs_msg_dds__Quaternion_& q) {
  if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z) || !std::isfinite(q.w)) return std::nullopt;
  const Eigen::Quaterniond r(q.w, q.x, q.y, q.z);
  if (std::abs(r.norm() - 1.0) > 1e-3) return std::nullopt;
  return r.normalized();
}
}  // namespace

FullStateMsg full_state_msg(const Setpoint& s, double stamp) {
  static char frame[] = "world";
  FullStateMsg m{};
  m.header.stamp = ros_time(stamp);
  m.header.frame_id = frame;
  m.pose.position = {s.position.x(), s.position.y(), s.position.z()};
  const Eigen::Quaterniond q(Eigen::AngleAxisd(s.yaw, Vec3::UnitZ()));
  m.pose.orientation = {q.x(), q.y(), q.z(), q.w()};
  m.twist.linear = {s.velocity.x(), s.velocity.y(), s.velocity.z()};
  m.twist.angular = {0.0, 0.0, 0.0};
  m.acc = {s.acceleration.x(), s.acceleration.y(), s.acceleration.z()};
  return m;
}

std::optional<Setpoint> setpoint_of(const FullStateMsg& m) {
  if (!finite(m.pose.position) || !finite(m.twist.linear) || !finite(m.twist.angular) || !finite(m.acc)) return std::nullopt;
  const auto q = rotation(m.pose.orientation);
  if (!q) return std::nullopt;
  Setpoint s;
  s.position = {m.pose.position.x, m.pose.position.y, m.pose.position.z};
  s.velocity = {m.twist.linear.x, m.twist.linear.y, m.twist.linear.z};
  s.acceleration = {m.acc.x, m.acc.y, m.acc.z};
  const Vec3 forward = q->toRotationMatrix().col(0);
  s.yaw = std::atan2(forward.y(), forward.x());
  return s;
}

std::optional<PoseSample> pose_of(const PoseStampedMsg& m) {
  if (!finite(m.pose.position)) return std::nullopt;
  const auto q = rotation(m.pose.orientation);
  if (!q) return std::nullopt;
  PoseSample p;
  p.position = {m.pose.position.x, m.pose.position.y, m.pose.position.z};
  p.attitude = q->toRotationMatrix();
  p.stamp = static_cast<double>(m.header.stamp.sec) + 1e-9 * static_cast<double>(m.header.stamp.nanosec);
  return p;
}

}  // namespace ef::bridge
