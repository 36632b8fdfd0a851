// The Individual Systems in one process (local_fleet.hpp).
#include "sim/local_fleet.hpp"

#include <chrono>

#include "core/frame.hpp"
#include "individual/avoidance/neighbourhood.hpp"
#include "sim/fault_margin.hpp"

namespace ef::sim {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
}  // namespace

individual::IndividualConfig fleet_individual_config(const Scenario& sc, std::shared_ptr<const FreeSpace> space) {
  auto config = individual::individual_config(sc.vehicle);
  config.sensing = sc.sensing;
  config.wind = sc.wind;
  config.seed = sc.seed;
  config.altitude = sc.domain.altitude;
  config.space = std::move(space);
  return config;
}

std::vector<std::string> vehicle_ids(const Scenario& sc) {
  std::vector<std::string> out;
  for (const auto& v : sc.vehicles) out.push_back(v.id);
  return out;
}

std::vector<Vec3> vehicle_starts(const Scenario& sc) {
  std::vector<Vec3> out;
  for (const auto& v : sc.vehicles) out.push_back(to_flight(sc, v.start));
  return out;
}

std::shared_ptr<const FreeSpace> mission_space(const Scenario& sc) {
  return std::make_shared<const FreeSpace>(sc.grid, sc.domain.obstacles,
                                           avoidance::avoidance_config(sc.vehicle).wall_clearance);
}

avoidance::AvoidanceConfig mission_avoidance(const Scenario& sc) {
  return with_fault_margin(avoidance::avoidance_config(sc.vehicle), sc);
}

LocalFleet::LocalFleet(const Scenario& sc, std::shared_ptr<const FreeSpace> space,
                       const avoidance::AvoidanceConfig& avoidance)
    : planner_(sc.grid, flight_frame(sc.domain), space), filter_(avoidance, space) {
  const auto config = fleet_individual_config(sc, space);
  uavs_.reserve(sc.vehicles.size());
  for (std::size_t i = 0; i < sc.vehicles.size(); ++i)
    uavs_.emplace_back(static_cast<int>(i), sc.vehicles[i].id, config, to_flight(sc, sc.vehicles[i].start));
  last_command_.resize(uavs_.size());
}

std::optional<GoalOutcome> LocalFleet::set_goal(const Goal& goal) {
  auto& uav = uavs_[static_cast<std::size_t>(goal.vehicle)];
  const auto t0 = Clock::now();
  GoalOutcome out;
  out.goal = goal;
  out.from = uav.state().position;
  out.same_flight = uav.has_goal() && same_flight(uav.goal(), goal);
  out.planned = uav.set_goal(goal, planner_);
  if (goal.kind == Goal::Kind::event && out.planned) {
    out.path.push_back(out.from);
    for (const Vec3& p : uav.remaining_path()) out.path.push_back(p);
  }
  times_.planning += seconds_since(t0);
  return out;
}

void LocalFleet::begin_period(double t, PeriodReport& report) {
  auto t0 = Clock::now();
  flying_.clear();
  for (std::size_t i = 0; i < uavs_.size(); ++i)
    if (uavs_[i].airborne()) flying_.push_back(i);
  const std::size_t n = flying_.size();
  states_.resize(n);
  setpoints_.resize(n);
  passive_.resize(n);
  ids_.resize(n);
  commands_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t v = flying_[k];
    // The safety filter works on what each UAV measures of itself and sends its neighbours (sensing).
    states_[k] = uavs_[v].measured_state();
    setpoints_[k] = uavs_[v].control();
    // A landing UAV flies its descent whatever it is told: its neighbours keep the distance alone.
    // So does one that its watchdog holds or whose link is down.
    passive_[k] = uavs_[v].obeys_setpoints() ? 0 : 1;
    ids_[k] = states_[k].vehicle;
    commands_[k] = passive_[k] == 0 ? last_command_[v].value_or(states_[k].velocity) : states_[k].velocity;
  }
  unfiltered_ = setpoints_;
  times_.following += seconds_since(t0);
  t0 = Clock::now();
  filter_.filter(states_, setpoints_, passive_, ids_, commands_);
  times_.avoidance += seconds_since(t0);
  std::fill(last_command_.begin(), last_command_.end(), std::nullopt);
  for (std::size_t k = 0; k < n; ++k)
    if (passive_[k] == 0) last_command_[flying_[k]] = avoidance::commanded_velocity(filter_.config(), states_[k], setpoints_[k]);
  report.goals.clear();
  report.flying = flying_;
  report.changed.resize(n);
  report.arrivals.clear();
  for (std::size_t k = 0; k < n; ++k) {
    report.changed[k] = setpoints_[k].position != unfiltered_[k].position ||
                        setpoints_[k].velocity != unfiltered_[k].velocity ||
                        setpoints_[k].acceleration != unfiltered_[k].acceleration;
    if (auto arrival = uavs_[flying_[k]].arrival()) {
      arrival->time = t;  // stamped by the mission's clock
      report.arrivals.push_back(*arrival);
    }
  }
}

void LocalFleet::step() {
  // Vehicles that are landing ignore set-points but still fly their descent. The controllers one by one,
  // then the physics of the whole fleet together, four vehicles at a time (the same result).
  batch_vehicles_.clear();
  batch_quads_.clear();
  batch_commands_.clear();
  for (std::size_t k = 0; k < flying_.size(); ++k) {
    auto& uav = uavs_[flying_[k]];
    if (!uav.begin_step(setpoints_[k])) continue;
    auto& stack = uav.flight_stack();
    if (stack.physics_substeps() != 1) {
      stack.step_physics();
      stack.end_step();
      continue;
    }
    batch_vehicles_.push_back(flying_[k]);
    batch_quads_.push_back(&stack.physics());
    batch_commands_.push_back(&stack.rotor_command());
  }
  vehicle::step_quadcopters(batch_quads_.data(), batch_commands_.data(), batch_quads_.size(),
                            control::FlightStack::step_seconds);
  for (const std::size_t v : batch_vehicles_) uavs_[v].end_step();
}

}  // namespace ef::sim
