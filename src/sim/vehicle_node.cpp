// One UAV on the mission's clock, alone (vehicle_node.hpp).
#include "sim/vehicle_node.hpp"

#include <algorithm>

#include "core/error.hpp"
#include "core/frame.hpp"
#include "individual/avoidance/neighbourhood.hpp"
#include "sim/local_fleet.hpp"

namespace ef::sim {

VehicleNode::VehicleNode(const Scenario& sc, std::size_t vehicle, std::shared_ptr<const FreeSpace> space,
                         const avoidance::AvoidanceConfig& avoidance, bool external)
    : vehicle_(vehicle),
      config_([&] {
        auto c = fleet_individual_config(sc, space);
        c.external_vehicle = external;
        return c;
      }()),
      uav_(static_cast<int>(vehicle), sc.vehicles.at(vehicle).id, config_, to_flight(sc, sc.vehicles.at(vehicle).start)),
      planner_(sc.grid, flight_frame(sc.domain), space),
      space_(std::move(space)),
      avoidance_(avoidance),
      observed_(uav_.state().position) {}

void VehicleNode::observe(const Vec3& position, const Eigen::Matrix3d& attitude, double stamp, double t) {
  observed_ = uav_.state().position;
  uav_.observe(position, attitude, stamp, t);
}

void VehicleNode::apply(const VehicleCommand& c) {
  switch (c.kind) {
    case VehicleCommand::Kind::goal: {
      GoalOutcome out;
      out.goal = c.goal;
      out.from = uav_.state().position;
      out.same_flight = uav_.has_goal() && same_flight(uav_.goal(), c.goal);
      out.planned = uav_.set_goal(c.goal, planner_);
      if (c.goal.kind == Goal::Kind::event && out.planned) {
        out.path.push_back(out.from);
        for (const Vec3& p : uav_.remaining_path()) out.path.push_back(p);
      }
      outcomes_.push_back(std::move(out));
      break;
    }
    case VehicleCommand::Kind::land: uav_.land(); break;
    case VehicleCommand::Kind::restart: uav_.restart(c.value); break;
    case VehicleCommand::Kind::link: uav_.set_link(c.up); break;
    case VehicleCommand::Kind::rotor: uav_.set_rotor_efficiency(c.rotor, c.value); break;
    case VehicleCommand::Kind::place:
      uav_ = individual::IndividualSystem(static_cast<int>(vehicle_), uav_.id(), config_, c.goal.position);
      last_command_.reset();
      break;
  }
}

std::optional<avoidance::NeighbourMessage> VehicleNode::begin_period() {
  message_.reset();
  if (!uav_.airborne()) {
    last_command_.reset();
    return std::nullopt;
  }
  avoidance::NeighbourMessage m;
  m.id = static_cast<int>(vehicle_);
  // The safety filter works on what the UAV measures of itself (sensing), as in one process.
  m.state = uav_.measured_state();
  m.reference = uav_.control();
  m.passive = !uav_.obeys_setpoints();
  m.command = m.passive ? m.state.velocity : last_command_.value_or(m.state.velocity);
  reference_ = m.reference;
  message_ = m;
  return m;
}

PeriodAccount VehicleNode::finish_period(double t, std::span<const avoidance::NeighbourMessage> fleet, int steps) {
  PeriodAccount account;
  account.goals = std::move(outcomes_);
  outcomes_.clear();
  if (message_) {
    account.flying = true;
    // Every vehicle's authority, then its speed scale, from the messages (what each of them computes and
    // would publish: vehicle_filter.hpp's three steps, all heard at once), then this one's set-point.
    fleet_.assign(fleet.begin(), fleet.end());
    std::sort(fleet_.begin(), fleet_.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
    const auto self = std::find_if(fleet_.begin(), fleet_.end(), [&](const auto& m) { return m.id == message_->id; });
    if (self == fleet_.end()) throw MissionError("a UAV's own message is missing from its period's fleet");
    const auto neighbours_of = [&](std::size_t i) {
      others_.clear();
      for (std::size_t j = 0; j < fleet_.size(); ++j)
        if (j != i) others_.push_back(fleet_[j]);
      return std::span<const avoidance::NeighbourMessage>(others_);
    };
    std::vector<double> value(fleet_.size());
    for (std::size_t i = 0; i < fleet_.size(); ++i) value[i] = avoidance::vehicle_authority(avoidance_, fleet_[i], neighbours_of(i));
    for (std::size_t i = 0; i < fleet_.size(); ++i) fleet_[i].authority = value[i];
    for (std::size_t i = 0; i < fleet_.size(); ++i) value[i] = avoidance::vehicle_speed_scale(avoidance_, fleet_[i], neighbours_of(i));
    for (std::size_t i = 0; i < fleet_.size(); ++i) fleet_[i].speed_scale = value[i];
    const auto i = static_cast<std::size_t>(self - fleet_.begin());
    const Setpoint setpoint = avoidance::filter_vehicle(avoidance_, fleet_[i], neighbours_of(i), space_.get());
    account.changed = setpoint.position != reference_.position || setpoint.velocity != reference_.velocity ||
                      setpoint.acceleration != reference_.acceleration;
    last_command_.reset();
    if (!message_->passive) last_command_ = avoidance::commanded_velocity(avoidance_, message_->state, setpoint);
    if (auto arrival = uav_.arrival()) {
      arrival->time = t;
      account.arrival = *arrival;
    }
    account.steps.reserve(static_cast<std::size_t>(steps));
    if (uav_.external()) {
      uav_.step(setpoint);  // handed on: the vehicle flies it on its own
      const Vec3 now = uav_.state().position;
      for (int s = 1; s <= steps; ++s) account.steps.push_back(observed_ + (now - observed_) * (double(s) / steps));
    }
    for (int s = 0; s < steps && !uav_.external(); ++s) {
      uav_.step(setpoint);
      account.steps.push_back(uav_.state().position);
    }
  }
  account.status = status();
  return account;
}

void VehicleNode::hold() {
  Goal here;
  here.vehicle = static_cast<int>(vehicle_);
  here.kind = Goal::Kind::coverage;
  here.position = uav_.state().position;
  apply(VehicleCommand{VehicleCommand::Kind::goal, here.vehicle, here, 0.0, 0, true});
  outcomes_.clear();
}

PeriodAccount VehicleNode::fly_alone(double t, int steps) {
  std::vector<avoidance::NeighbourMessage> self;
  if (auto m = begin_period()) self.push_back(*m);
  return finish_period(t, self, steps);
}

VehicleStatusReport VehicleNode::status() const {
  VehicleStatusReport s;
  s.state = uav_.state();
  s.airborne = uav_.airborne();
  s.landing_or_landed = uav_.landing_or_landed();
  s.link_up = uav_.link_up();
  s.degraded = uav_.supervisor().degraded();
  s.verdict = uav_.supervisor().verdict();
  s.has_goal = uav_.has_goal();
  s.goal = uav_.goal();
  s.distance_to_goal = uav_.distance_to_goal();
  s.planning_failures = uav_.planning_failures();
  s.path = uav_.remaining_path();
  return s;
}

}  // namespace ef::sim
