// The Individual Systems elsewhere, mirrored (mirrored_fleet.hpp).
#include "sim/mirrored_fleet.hpp"

#include "core/error.hpp"

namespace ef::sim {

MirroredFleet::MirroredFleet(std::vector<std::string> ids, const std::vector<Vec3>& starts, int steps_per_period)
    : ids_(std::move(ids)), mirror_(ids_.size()), steps_per_period_(steps_per_period) {
  for (std::size_t v = 0; v < mirror_.size(); ++v) {
    mirror_[v].state.vehicle = static_cast<int>(v);
    mirror_[v].state.position = starts.at(v);
  }
}

// What a command is known to change at once; the next account says the rest.
std::optional<GoalOutcome> MirroredFleet::set_goal(const Goal& goal) {
  auto& m = mirror_.at(static_cast<std::size_t>(goal.vehicle));
  m.has_goal = true;
  m.goal = goal;
  m.distance_to_goal = (m.state.position - goal.position).norm();
  queued_.push_back(VehicleCommand{VehicleCommand::Kind::goal, goal.vehicle, goal, 0.0, 0, true});
  return std::nullopt;
}

void MirroredFleet::land(std::size_t v) {
  mirror_.at(v).landing_or_landed = true;
  queued_.push_back(VehicleCommand{VehicleCommand::Kind::land, static_cast<int>(v), Goal{}, 0.0, 0, true});
}

void MirroredFleet::restart(std::size_t v, double altitude_z) {
  auto& m = mirror_.at(v);
  m.airborne = true;
  m.landing_or_landed = false;
  m.state.position.z() = altitude_z;
  queued_.push_back(VehicleCommand{VehicleCommand::Kind::restart, static_cast<int>(v), Goal{}, altitude_z, 0, true});
}

void MirroredFleet::set_link(std::size_t v, bool up) {
  mirror_.at(v).link_up = up;
  queued_.push_back(VehicleCommand{VehicleCommand::Kind::link, static_cast<int>(v), Goal{}, 0.0, 0, up});
}

void MirroredFleet::set_rotor_efficiency(std::size_t v, int rotor, double efficiency) {
  queued_.push_back(VehicleCommand{VehicleCommand::Kind::rotor, static_cast<int>(v), Goal{}, efficiency, rotor, true});
}

void MirroredFleet::begin_period(double t, PeriodReport& report) {
  // A period cut short (advance() stopped inside it) ends first.
  if (!accounts_.empty())
    for (std::size_t v = 0; v < mirror_.size(); ++v) mirror_[v] = accounts_[v].status;
  accounts_ = exchange(t, queued_);
  queued_.clear();
  if (accounts_.size() != mirror_.size()) throw MissionError("a control period's accounts are not the fleet's");
  step_ = 0;
  report.goals.clear();
  report.flying.clear();
  report.changed.clear();
  report.arrivals.clear();
  for (std::size_t v = 0; v < accounts_.size(); ++v) {
    auto& a = accounts_[v];
    for (auto& g : a.goals) report.goals.push_back(std::move(g));
    if (!a.flying) continue;
    report.flying.push_back(v);
    report.changed.push_back(a.changed ? 1 : 0);
    if (a.arrival) report.arrivals.push_back(*a.arrival);
  }
}

void MirroredFleet::step() {
  ++step_;
  if (step_ == steps_per_period_) {
    for (std::size_t v = 0; v < mirror_.size(); ++v) mirror_[v] = accounts_[v].status;
    accounts_.clear();
  }
}

Vec3 MirroredFleet::position(std::size_t v) const {
  if (accounts_.empty()) return mirror_[v].state.position;
  const auto& steps = accounts_[v].steps;
  return steps.empty() ? mirror_[v].state.position : steps[static_cast<std::size_t>(step_ - 1)];
}

}  // namespace ef::sim
