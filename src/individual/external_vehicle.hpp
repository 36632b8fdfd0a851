// A vehicle flown by a flight controller of its own: a Crazyflie's on-board position controller behind
// Crazyswarm2's server (`eventfleet uav --backend crazyswarm2`, docs/fleet.md). The Individual System then
// plans, follows and avoids as ever (Fig. 4's first two blocks), but the third block, the UAV with its
// PID position control, is elsewhere: this class is what the Individual System sees of it. It knows the
// vehicle from pose measurements (position and attitude, with the measurement's own time stamp) and turns
// each period's set-point into the command to send: the set-point itself while flying, a straight descent
// while landing, none once landed.
#pragma once

#include <optional>

#include "core/messages.hpp"
#include "core/vec.hpp"

namespace ef::individual {

class ExternalVehicle {
 public:
  enum class Mode { flying, landing, landed };
  static constexpr double landing_speed = 0.3;      // m/s, as the simulated flight stack's
  static constexpr double landed_height = 0.03;     // m above the floor: down
  static constexpr double velocity_time_constant = 0.03;  // s: the low-pass on the pose differences

  // Hovering at `start` (the vehicle is flying there when the mission starts).
  explicit ExternalVehicle(const Vec3& start);

  // A pose measured at `stamp` (s, the measurement's clock). The velocity is the difference of successive
  // poses over their stamps, through a first-order low-pass (time constant velocity_time_constant); a pose
  // with a stamp not after the last one's is taken for its position alone.
  void observe(const Vec3& position, const Eigen::Matrix3d& attitude, double stamp);
  // The state as last measured, at the mission's time `time`.
  VehicleState state(int vehicle, double time) const;
  Mode mode() const { return mode_; }

  // Lands where it is now, starting at mission time `time`.
  void land(double time);
  // Flying again (a take-off after a landing: the Individual System's hold set-point lifts it).
  void take_off();
  // The command for the filtered `setpoint` at mission time `time`: the set-point while flying; while
  // landing, the descent from where land() was called (x, y held, z down at landing_speed to the floor,
  // z = 0), until the vehicle is measured within landed_height of the floor; none once landed.
  std::optional<Setpoint> command(const Setpoint& setpoint, double time);

 private:
  Vec3 position_, velocity_ = Vec3::Zero();
  Eigen::Matrix3d attitude_ = Eigen::Matrix3d::Identity();
  std::optional<double> stamp_;
  Mode mode_ = Mode::flying;
  Vec3 landing_point_ = Vec3::Zero();
  double landing_start_ = 0.0;
};

}  // namespace ef::individual
