// One UAV's Individual System; see individual_system.hpp.
#include "individual/individual_system.hpp"

#include "core/rng.hpp"

namespace ef::individual {

IndividualConfig individual_config(const VehicleConfig& vehicle) {
  IndividualConfig c;
  c.params = vehicle::model_by_name(vehicle.model, vehicle.layout);
  c.gains = control::default_gains(c.params);
  c.follower = following::follower_config(vehicle);
  c.arrival_radius = vehicle.arrival_radius;
  return c;
}

IndividualSystem::IndividualSystem(int vehicle, std::string id, const IndividualConfig& config, const Vec3& start)
    : vehicle_(vehicle), id_(std::move(id)), config_(config), stack_(config_.params, config_.gains) {
  stack_.reset_hover(start, 0.0, 0.0);
  hold_.position = start;
  if (config_.external_vehicle) {
    external_.emplace(start);
    return;
  }
  // Each vehicle's own streams, apart from every other draw of the scenario.
  const Rng root(config_.seed);
  const auto index = static_cast<std::uint64_t>(vehicle);
  if (config_.sensing.active()) {
    sensor_.emplace(config_.sensing, root.split(0x5e45000000ull + index).next(), control::FlightStack::step_seconds,
                    control::FlightStack::position_period);
    sensor_->reset(start, Vec3::Zero());
    stack_.set_measurement(start, Vec3::Zero());
  }
  if (config_.wind.active()) {
    wind_.emplace(config_.wind, root.split(0x817d000000ull + index).next(), config_.altitude,
                  control::FlightStack::step_seconds);
    stack_.set_air_velocity(wind_->air_velocity());
  }
}

void IndividualSystem::step(const Setpoint& setpoint) {
  if (external_) {
    // The real vehicle flies it: handed on (its link down: nothing goes out, and its own watchdog acts).
    external_command_.reset();
    if (link_up_) external_command_ = external_->command(setpoint, external_time_);
    return;
  }
  if (!begin_step(setpoint)) return;
  stack_.step_physics();
  stack_.end_step();
}

bool IndividualSystem::begin_step(const Setpoint& setpoint, bool mix_later) {
  if (external_) {  // nothing to simulate
    step(setpoint);
    return false;
  }
  if (wind_) stack_.set_air_velocity(wind_->advance(stack_.time() + control::FlightStack::step_seconds));
  if (sensor_) {
    const VehicleState s = stack_.state();
    const auto& m = sensor_->update(s.position, s.velocity);
    stack_.set_measurement(m.position, m.velocity);
  }
  return link_up_ ? stack_.begin_step(setpoint, mix_later) : stack_.begin_step_without_setpoint(mix_later);
}

void IndividualSystem::observe(const Vec3& position, const Eigen::Matrix3d& attitude, double stamp, double time) {
  if (!external_) return;
  external_->observe(position, attitude, stamp);
  external_time_ = time;
}

void IndividualSystem::set_rotor_efficiency(int rotor, double efficiency) {
  if (external_) return;  // a real rotor is as it is
  vehicle::RotorVector e = stack_.quadcopter().rotor_efficiency();
  e[rotor - 1] = efficiency;
  stack_.set_rotor_efficiency(e);
}

bool IndividualSystem::set_goal(const Goal& goal, planning::PathPlanner& planner) {
  goal_ = goal;
  has_goal_ = true;
  const bool landing = external_ ? external_->mode() == ExternalVehicle::Mode::landing
                                 : stack_.mode() == control::FlightMode::landing;
  if (!airborne() || landing) return false;
  const Vec3 here = state().position;
  auto path = planner.plan(here, goal.hover.value_or(goal.position));
  if (path.empty()) {
    ++planning_failures_;
    follower_.reset();
    hold_ = Setpoint{};
    hold_.position = here;
    return false;
  }
  follower_.emplace(std::move(path), config_.follower);
  return true;
}

void IndividualSystem::follow(std::vector<Vec3> waypoints) { follower_.emplace(std::move(waypoints), config_.follower); }

Setpoint IndividualSystem::control() {
  Setpoint s = follower_ ? follower_->update(measured_state()) : hold_;
  if (config_.space && config_.space->bounded()) {
    const Vec3 clamped = config_.space->clamp(s.position);
    const Vec3 push = clamped - s.position;
    const double length = push.norm();
    if (length > 0.0) {
      s.position = clamped;
      const Vec3 out = push / length;  // away from the wall it was clamped at
      if (const double into = s.velocity.dot(out); into < 0.0) s.velocity -= into * out;
      if (const double into = s.acceleration.dot(out); into < 0.0) s.acceleration -= into * out;
    }
  }
  return s;
}

std::optional<Arrival> IndividualSystem::arrival() const {
  if (!has_goal_ || goal_.kind != Goal::Kind::event) return std::nullopt;
  const VehicleState s = state();
  if ((s.position - goal_.position).norm() > config_.arrival_radius) return std::nullopt;
  return Arrival{vehicle_, goal_.event, s.time, s.position};
}

void IndividualSystem::restart(double altitude_z) {
  Vec3 p = state().position;
  p[2] = altitude_z;
  if (external_) {
    external_->take_off();
    follower_.reset();
    hold_ = Setpoint{};
    hold_.position = p;
    return;
  }
  const double t = stack_.time();
  stack_ = control::FlightStack(config_.params, config_.gains);
  stack_.reset_hover(p, 0.0, t);
  if (sensor_) {
    sensor_->reset(p, Vec3::Zero());
    stack_.set_measurement(p, Vec3::Zero());
  }
  if (wind_) stack_.set_air_velocity(wind_->air_velocity());
  follower_.reset();
  hold_ = Setpoint{};
  hold_.position = p;
}

std::vector<Vec3> IndividualSystem::remaining_path() const {
  std::vector<Vec3> out;
  if (!follower_ || follower_->finished()) return out;
  const auto& w = follower_->waypoints();
  for (std::size_t i = follower_->segment() + 1; i < w.size(); ++i) out.push_back(w[i]);
  return out;
}

}  // namespace ef::individual
