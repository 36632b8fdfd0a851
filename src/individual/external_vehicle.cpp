// A vehicle flown by a flight controller of its own (external_vehicle.hpp).
#include "individual/external_vehicle.hpp"

#include <algorithm>

namespace ef::individual {

ExternalVehicle::ExternalVehicle(const Vec3& start) : position_(start) {}

void ExternalVehicle::observe(const Vec3& position, const Eigen::Matrix3d& attitude, double stamp) {
  if (stamp_ && stamp > *stamp_) {
    const double dt = stamp - *stamp_;
    const Vec3 measured = (position - position_) / dt;
    velocity_ += (dt / (velocity_time_constant + dt)) * (measured - velocity_);
  }
  if (!stamp_ || stamp > *stamp_) stamp_ = stamp;
  position_ = position;
  attitude_ = attitude;
  if (mode_ == Mode::landing && position_[2] <= landed_height) {
    mode_ = Mode::landed;
    velocity_ = Vec3::Zero();
  }
}

VehicleState ExternalVehicle::state(int vehicle, double time) const {
  VehicleState s;
  s.vehicle = vehicle;
  s.time = time;
  s.position = position_;
  s.velocity = mode_ == Mode::landed ? Vec3::Zero() : velocity_;
  s.attitude = attitude_;
  return s;
}

void ExternalVehicle::land(double time) {
  if (mode_ != Mode::flying) return;
  mode_ = Mode::landing;
  landing_point_ = position_;
  landing_start_ = time;
}

void ExternalVehicle::take_off() { mode_ = Mode::flying; }

std::optional<Setpoint> ExternalVehicle::command(const Setpoint& setpoint, double time) {
  switch (mode_) {
    case Mode::flying: return setpoint;
    case Mode::landed: return std::nullopt;
    case Mode::landing: {
      Setpoint down;
      down.position = landing_point_;
      down.position[2] = std::max(0.0, landing_point_[2] - landing_speed * (time - landing_start_));
      if (down.position[2] > 0.0) down.velocity = Vec3(0.0, 0.0, -landing_speed);
      return down;
    }
  }
  return std::nullopt;
}

}  // namespace ef::individual
