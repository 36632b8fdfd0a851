// The Individual Systems in one process (local_fleet.hpp).
#include "sim/local_fleet.hpp"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <utility>

#include "core/frame.hpp"
#include "core/parallel.hpp"
#include "individual/avoidance/neighbourhood.hpp"
#include "sim/fault_margin.hpp"

namespace ef::sim {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The fewest vehicles a part of step() is given: one vehicle's step takes about 0.1 us, and handing a part
// to another thread about 1 us, so smaller fleets step on the calling thread alone.
constexpr std::size_t kVehiclesPerPart = 8;

// The parts of n flying vehicles on up to `threads` threads, and part p of them: consecutive vehicles, as
// even as can be. Which part a vehicle falls in changes nothing it computes.
int part_count(std::size_t n, std::size_t threads) {
  return static_cast<int>(std::clamp<std::size_t>(n / kVehiclesPerPart, 1, threads));
}
std::pair<std::size_t, std::size_t> part_range(std::size_t n, int parts, int part) {
  const auto p = static_cast<std::size_t>(part), of = static_cast<std::size_t>(parts);
  return {n * p / of, n * (p + 1) / of};
}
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

int fleet_threads(int requested, std::size_t vehicles) {
  if (requested > 0) return requested;
  return vehicles >= kPooledFleet ? hardware_threads() : 1;
}

LocalFleet::LocalFleet(const Scenario& sc, std::shared_ptr<const FreeSpace> space,
                       const avoidance::AvoidanceConfig& avoidance, int threads)
    : planner_(sc.grid, flight_frame(sc.domain), space),
      threads_(fleet_threads(threads, sc.vehicles.size())),
      filter_(avoidance, space, threads_) {
  const auto config = fleet_individual_config(sc, space);
  uavs_.reserve(sc.vehicles.size());
  for (std::size_t i = 0; i < sc.vehicles.size(); ++i)
    uavs_.emplace_back(static_cast<int>(i), sc.vehicles[i].id, config, to_flight(sc, sc.vehicles[i].start));
  last_command_.resize(uavs_.size());
  batches_.resize(static_cast<std::size_t>(threads_));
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
  // Each UAV's path follower on its own, in parts as step_period() cuts the fleet: a follower reads and
  // writes its own UAV alone.
  const int parts = part_count(n, batches_.size());
  run_parts(parts, [&](int part) {
    const auto [begin, end] = part_range(n, parts, part);
    for (std::size_t k = begin; k < end; ++k) {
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
  });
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

void LocalFleet::step_period(int count, const std::vector<std::size_t>& flying, std::vector<Vec3>* positions) {
  // The fleet in `parts` runs of consecutive flying vehicles, as even as can be, each stepped through the
  // `count` steps on its own: what a part computes does not depend on the others. One hand-over per period,
  // not per step: a 1 ms step of 100 vehicles takes about 10 us, and handed over step by step the pool's
  // other thread took almost none of them (bench_mission: the process's CPU time was the main thread's).
  assert(flying.size() == flying_.size());
  (void)flying;  // the period's: flying_
  const std::size_t n = flying_.size();
  if (positions) positions->resize(static_cast<std::size_t>(count) * n);
  const int parts = part_count(n, batches_.size());
  run_parts(parts, [&](int part) {
    const auto [begin, end] = part_range(n, parts, part);
    for (int s = 0; s < count; ++s) {
      step_part(begin, end, batches_[static_cast<std::size_t>(part)]);
      if (!positions) continue;
      Vec3* after = positions->data() + static_cast<std::size_t>(s) * n;
      for (std::size_t k = begin; k < end; ++k) after[k] = uavs_[flying_[k]].state().position;
    }
  });
}

// One step of the flying vehicles [begin, end): the controllers one by one, then their mixers together
// and their physics together, four vehicles at a time (the same result as one by one). Vehicles that are
// landing ignore set-points but still fly their descent.
void LocalFleet::step_part(std::size_t begin, std::size_t end, Batch& batch) {
  batch.vehicles.clear();
  batch.quads.clear();
  batch.commands.clear();
  batch.mixing.clear();
  batch.wrenches.clear();
  batch.mixes.clear();
  for (std::size_t k = begin; k < end; ++k) {
    auto& uav = uavs_[flying_[k]];
    const bool together = uav.flight_stack().physics_substeps() == 1;
    if (!uav.begin_step(setpoints_[k], together)) continue;
    auto& stack = uav.flight_stack();
    if (!together) {
      stack.step_physics();
      stack.end_step();
      continue;
    }
    if (const vehicle::Wrench* w = stack.pending_wrench()) {
      batch.mixing.push_back(&stack.quadcopter());
      batch.wrenches.push_back(w);
      batch.mixes.push_back(&stack.mix_output());
    }
    batch.vehicles.push_back(flying_[k]);
    batch.quads.push_back(&stack.physics());
    batch.commands.push_back(&stack.rotor_command());
  }
  vehicle::mix_wrenches(batch.mixing.data(), batch.wrenches.data(), batch.mixes.data(), batch.mixing.size());
  vehicle::step_quadcopters(batch.quads.data(), batch.commands.data(), batch.quads.size(),
                            control::FlightStack::step_seconds);
  for (const std::size_t v : batch.vehicles) uavs_[v].end_step();
}

}  // namespace ef::sim
