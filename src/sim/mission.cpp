// The mission simulation (see mission.hpp): the clock and the wiring, nothing more. One clock, in 1 ms
// steps, drives the blocks:
//   every 100 ms  failures and new events into the Group System, then its tick: service ends, Event
//                 Handling, re-coverage; its goals go to the Individual Systems;
//   every 10 ms   each Individual System's path follower, then the safety filter across the fleet, then
//                 the arrival reports back to the Group System;
//   every 1 ms    each flight stack (PID cascade + quadcopter dynamics);
//   every 20 ms   the metrics (separation) and the 50 Hz trajectory samples.
// The blocks meet only through messages.hpp's value types: Event in, Goal and Assignment out to the
// vehicles, VehicleState and Arrival back.
#include "sim/mission.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/frame.hpp"
#include "core/messages.hpp"
#include "individual/avoidance/neighbourhood.hpp"
#include "individual/avoidance/safety_filter.hpp"
#include "sim/fault_margin.hpp"
#include "individual/individual_system.hpp"
#include "individual/planning/flight_path.hpp"
#include "sim/event_source.hpp"
#include "sim/separation_watch.hpp"
#include "vehicle/quadcopter_batch.hpp"

namespace ef::sim {

namespace {

constexpr int kGroupPeriod = 100;   // steps (ms): the Group System runs at 10 Hz
constexpr int kControlPeriod = 10;  // the path follower and avoidance at 100 Hz (the position loop's rate)
constexpr int kSamplePeriod = 20;   // metrics and trajectory at 50 Hz (cli.md: at least 50 samples/s)
// Without a duration the mission ends when every event is served or rejected (cli.md), once the free UAVs
// have settled at their coverage targets, or this long after the last event was done if they cannot.
constexpr double kSettleCap = 60.0;  // s
// Where a UAV on an event of m >= 2 holds: this share of arrival_radius outside its slot, away from the
// event (dispatch/hover_point.hpp; docs/mission.md, "Holding outside the ring"). 0.5 and 0.8 measured too.
constexpr double kHoverShare = 0.7;

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// How far apart coverage targets are kept (ERRATA note 8 asks for at least vehicle.separation). The
// safety filter's passing layer slows every pair whose references come within its pass_range to
// pass_speed (src/individual/avoidance/avoidance_config.hpp), so free UAVs parked closer than that would
// crawl at pass_speed whenever they leave together for the same event, and drift while they hover.
// Measured on scenarios/multi-uav.yaml (docs/mission.md): two UAVs dispatched from targets 0.55 m apart
// flew 2.8 m at 0.28 m/s. The targets are therefore kept a pass_range apart.
group::GroupOptions group_options(const Scenario& sc, const MissionOptions& options,
                                  const avoidance::AvoidanceConfig& avoid) {
  group::GroupOptions g;
  g.policy = options.policy;
  g.hold_partial = options.hold_partial;
  g.target_spacing = std::max(sc.vehicle.separation, avoid.pass_range);
  g.wall_clearance = avoid.wall_clearance;
  g.slot_spacing = avoid.safety_distance();
  // With faults the filter keeps the vehicles farther apart than the normative ring allows them to sit.
  if (fault_margin(sc) > 0.0) g.ring_spacing = avoid.safety_distance();
  g.hover_offset = kHoverShare * sc.vehicle.arrival_radius;
  return g;
}

std::vector<Vec3> start_positions(const Scenario& sc) {
  std::vector<Vec3> out;
  for (const auto& v : sc.vehicles) out.push_back(to_flight(sc, v.start));
  return out;
}

}  // namespace

struct Mission::Impl {
  Scenario sc;
  MissionOptions options;
  std::shared_ptr<const FreeSpace> space;  // the walls: the filter's wall barrier and the followers' clamp
  avoidance::SafetyFilter filter;
  group::GroupSystem group;
  std::vector<individual::IndividualSystem> uavs;
  // One step's batch of physics (step_once), kept to spare the allocations.
  std::vector<std::size_t> batch_vehicles;
  std::vector<vehicle::Quadcopter*> batch_quads;
  std::vector<const vehicle::RotorVector*> batch_commands;
  planning::GridFlightPlanner planner;
  EventSource source;
  std::vector<std::string> event_sources;  // per event id: "scripted", "poisson" or "external"
  std::vector<bool> failure_applied;
  // Per vehicle: when its lost link comes back; what its supervisor did that the mission has handled.
  std::vector<std::optional<double>> link_restore;
  std::vector<control::SupervisorVerdict> taken_down;  // nominal: flying for the Group System
  std::vector<std::uint8_t> held, degraded;
  std::vector<std::uint8_t> restart_pending;  // back in service once down and clear (fail())
  int supervisor_holds = 0, supervisor_landings = 0, supervisor_cuts = 0;
  std::int64_t steps = 0;
  bool closed = false;
  mutable std::optional<double> done_since;  // without a duration: since when every event is done
  std::optional<double> duration;
  MissionMeter meter;
  // The separation at every 1 ms step (a bound of 30 m/s^2 on any vehicle's acceleration: three times the
  // Crazyflie's thrust-to-weight margin allows, free fall included).
  SeparationWatch watch;
  std::optional<FlightLog> flight_log;  // when options.record_flights
  BlockTimes times;
  mutable RegionsView regions_cache;
  mutable bool regions_cached = false;

  // Scratch.
  std::vector<VehicleState> states;
  std::vector<Setpoint> setpoints;
  std::vector<Setpoint> unfiltered;   // the followers' set-points before the safety filter (flight log)
  std::vector<std::uint8_t> passive;  // per flying UAV: landing (ignores its set-point)
  std::vector<int> ids;               // per flying UAV: its vehicle index (the filter's tie-breaks)
  std::vector<Vec3> commands;         // per flying UAV: what its position loop commands now
  // Per vehicle: the velocity its last filtered set-point commands, while it flies them (not landing).
  std::vector<std::optional<Vec3>> last_command;
  std::vector<std::size_t> flying;
  std::vector<Vec3> positions;
  std::vector<std::uint8_t> counted;
  std::vector<Vec3> watch_positions, watch_velocities;
  std::vector<std::uint8_t> watch_counted;

  Impl(const Scenario& scenario, const MissionOptions& opts)
      : sc(scenario),
        options(opts),
        space(std::make_shared<const FreeSpace>(sc.grid, sc.domain.obstacles,
                                                avoidance::avoidance_config(sc.vehicle).wall_clearance)),
        filter(with_fault_margin(avoidance::avoidance_config(sc.vehicle), sc), space),
        group(sc, group_options(sc, opts, filter.config())),
        planner(sc.grid, flight_frame(sc.domain), space),
        source(sc),
        meter(start_positions(sc), sc.vehicle.separation, opts.record_trajectory),
        watch(sc.vehicle.separation, 30.0, kControlPeriod * control::FlightStack::step_seconds) {
    duration = options.duration ? options.duration : sc.duration;
    auto config = individual::individual_config(sc.vehicle);
    config.sensing = sc.sensing;
    config.wind = sc.wind;
    config.seed = sc.seed;
    config.altitude = sc.domain.altitude;
    config.space = space;
    const auto starts = start_positions(sc);
    uavs.reserve(sc.vehicles.size());
    for (std::size_t i = 0; i < sc.vehicles.size(); ++i)
      uavs.emplace_back(static_cast<int>(i), sc.vehicles[i].id, config, starts[i]);
    failure_applied.assign(sc.failures.size(), false);
    link_restore.assign(uavs.size(), std::nullopt);
    taken_down.assign(uavs.size(), control::SupervisorVerdict::nominal);
    held.assign(uavs.size(), 0);
    degraded.assign(uavs.size(), 0);
    restart_pending.assign(uavs.size(), 0);
    if (options.record_flights) flight_log.emplace(uavs.size());
    send(group.start(vehicle_states()));
  }

  double now() const { return static_cast<double>(steps) * control::FlightStack::step_seconds; }
  int fleet_size() const { return static_cast<int>(uavs.size()); }

  std::vector<VehicleState> vehicle_states() const {
    std::vector<VehicleState> out;
    out.reserve(uavs.size());
    for (const auto& u : uavs) out.push_back(u.state());
    return out;
  }

  // The Group System's goals to the Individual Systems, which plan their paths.
  void send(const group::GroupOutput& output) {
    const auto t0 = Clock::now();
    for (const Goal& goal : output.goals) {
      auto& uav = uavs[static_cast<std::size_t>(goal.vehicle)];
      const Vec3 from = uav.state().position;
      // Only where it holds changed (a UAV at its slot told to hold outside it): the same flight.
      const bool same_slot = uav.has_goal() && goal.kind == Goal::Kind::event && uav.goal().kind == goal.kind &&
                             uav.goal().event == goal.event && uav.goal().position == goal.position;
      const bool planned = uav.set_goal(goal, planner);
      if (!flight_log || same_slot) continue;
      if (goal.kind == Goal::Kind::event && planned) {
        std::vector<Vec3> path{from};
        for (const Vec3& p : uav.remaining_path()) path.push_back(p);
        flight_log->dispatched(goal.vehicle, goal.event, now(), from, goal.position, std::move(path));
      } else {
        flight_log->cancelled(goal.vehicle);
      }
    }
    times.planning += seconds_since(t0);
  }

  int add_event(const Vec3& position, int uavs_needed, double time, const std::string& origin) {
    Event e;
    e.time = time;
    e.position = position;
    e.uavs = uavs_needed;
    const int id = group.add_event(e);
    event_sources.push_back(origin);
    return id;
  }

  // A vehicle fails (it lands where it is) or comes back. Back in service: in the air, it flies on from where it is; on the ground, it takes off only
  // once nothing airborne is near its hover point (clear_above), and until then it stays failed to the
  // Group System while supervise() retries.
  void fail(std::size_t v, bool failed) {
    if (failed) {
      restart_pending[v] = 0;
      if (!group.set_failed(static_cast<int>(v), true)) return;
      if (flight_log) flight_log->cancelled(static_cast<int>(v));
      uavs[v].land();
      return;
    }
    if (group.vehicles()[v].status != VehicleStatus::failed) return;
    // Still in the air (landing, or falling after a cut): it takes over where it is, with no jump. On the
    // ground: a take-off to the altitude, once nothing is near its hover point.
    const bool in_air = uavs[v].airborne();
    if (!in_air && !clear_above(v)) {
      restart_pending[v] = 1;
      return;
    }
    restart_pending[v] = 0;
    group.set_failed(static_cast<int>(v), false);
    if (flight_log) flight_log->cancelled(static_cast<int>(v));
    taken_down[v] = control::SupervisorVerdict::nominal;
    uavs[v].restart(in_air ? uavs[v].state().position.z() : sc.domain.altitude);
  }

  void inject(const Failure& f, double t) {
    const int index = sc.vehicle_index(f.vehicle);
    if (index < 0) return;
    const auto v = static_cast<std::size_t>(index);
    switch (f.kind) {
      case FailureKind::land:
        fail(v, true);
        break;
      case FailureKind::link:
        uavs[v].set_link(false);
        if (f.duration) link_restore[v] = t + *f.duration;
        break;
      case FailureKind::rotor:
        uavs[v].set_rotor_efficiency(f.rotor, f.efficiency);
        break;
    }
  }

  // Nothing airborne near the point above a landed vehicle where its take-off puts it (restart() places it
  // there hovering): twice the filter's safety distance, so that it is not born inside a neighbour's.
  bool clear_above(std::size_t v) const {
    Vec3 p = uavs[v].state().position;
    p[2] = sc.domain.altitude;
    const double clear = 2.0 * filter.config().safety_distance();
    for (std::size_t i = 0; i < uavs.size(); ++i)
      if (i != v && uavs[i].airborne() && (uavs[i].state().position - p).norm() < clear) return false;
    return true;
  }

  // What the vehicles' supervisors decided since the last tick. A watchdog landing, a tumble cut or a
  // degraded vehicle is a failure to the Group System (its work is handed on); a vehicle the watchdog
  // landed is free again once it is down and its link is back.
  void supervise(double t) {
    for (std::size_t v = 0; v < uavs.size(); ++v) {
      if (link_restore[v] && t >= *link_restore[v] - 1e-9) {
        uavs[v].set_link(true);
        link_restore[v].reset();
      }
      const auto& supervisor = uavs[v].supervisor();
      const auto verdict = supervisor.verdict();
      // A degraded vehicle cannot fly what it is asked (it would hold its event's slot and never arrive):
      // it lands, and its work is handed on.
      if (supervisor.degraded() && !degraded[v]) {
        degraded[v] = 1;
        fail(v, true);
      }
      if (verdict == control::SupervisorVerdict::holding) {
        if (!held[v]) ++supervisor_holds;
        held[v] = 1;
      } else if (verdict == control::SupervisorVerdict::nominal) {
        held[v] = 0;
      }
      const bool down = verdict == control::SupervisorVerdict::landing || verdict == control::SupervisorVerdict::cut;
      if (down && taken_down[v] == control::SupervisorVerdict::nominal) {
        taken_down[v] = verdict;
        ++(verdict == control::SupervisorVerdict::cut ? supervisor_cuts : supervisor_landings);
        if (group.set_failed(static_cast<int>(v), true) && flight_log) flight_log->cancelled(static_cast<int>(v));
      }
      if (taken_down[v] == control::SupervisorVerdict::landing && uavs[v].link_up()) restart_pending[v] = 1;
      if (restart_pending[v]) fail(v, false);
    }
  }

  void group_tick() {
    const double t = now();
    for (std::size_t k = 0; k < sc.failures.size(); ++k) {
      if (failure_applied[k] || sc.failures[k].time > t) continue;
      failure_applied[k] = true;
      inject(sc.failures[k], t);
    }
    supervise(t);
    for (const auto& f : source.take_due(t)) {
      if (duration && f.time > *duration) continue;
      add_event(f.position, f.uavs, f.time, f.source);
    }
    send(group.tick(group::GroupInput{t, vehicle_states(), {}}));
  }

  void control_tick() {
    flying.clear();
    for (std::size_t i = 0; i < uavs.size(); ++i)
      if (uavs[i].airborne()) flying.push_back(i);
    states.resize(flying.size());
    setpoints.resize(flying.size());
    passive.resize(flying.size());
    ids.resize(flying.size());
    commands.resize(flying.size());
    last_command.resize(uavs.size());
    auto t0 = Clock::now();
    for (std::size_t k = 0; k < flying.size(); ++k) {
      // The safety filter works on what each UAV measures of itself and sends its neighbours (sensing).
      states[k] = uavs[flying[k]].measured_state();
      setpoints[k] = uavs[flying[k]].control();
      // A landing UAV flies its descent whatever it is told: its neighbours keep the distance alone.
      // So does one that its watchdog holds or whose link is down.
      passive[k] = uavs[flying[k]].obeys_setpoints() ? 0 : 1;
      ids[k] = states[k].vehicle;
      const std::size_t v = flying[k];
      commands[k] = passive[k] == 0 ? last_command[v].value_or(states[k].velocity) : states[k].velocity;
    }
    times.following += seconds_since(t0);
    watch_positions.resize(uavs.size());
    watch_velocities.resize(uavs.size());
    watch_counted.resize(uavs.size());
    for (std::size_t i = 0; i < uavs.size(); ++i) {
      const VehicleState s = uavs[i].state();
      watch_positions[i] = s.position;
      watch_velocities[i] = s.velocity;
      watch_counted[i] = uavs[i].airborne() && !uavs[i].landing_or_landed() ? 1 : 0;
    }
    watch.list_pairs(watch_positions, watch_velocities, watch_counted);
    if (flight_log) unfiltered = setpoints;
    t0 = Clock::now();
    filter.filter(states, setpoints, passive, ids, commands);
    times.avoidance += seconds_since(t0);
    std::fill(last_command.begin(), last_command.end(), std::nullopt);
    for (std::size_t k = 0; k < flying.size(); ++k)
      if (passive[k] == 0) last_command[flying[k]] = avoidance::commanded_velocity(filter.config(), states[k], setpoints[k]);
    const double t = now();
    for (std::size_t k = 0; k < flying.size(); ++k) {
      const std::size_t v = flying[k];
      meter.moved(v, uavs[v].state().position);  // the true path
      if (flight_log) {
        const bool changed = setpoints[k].position != unfiltered[k].position ||
                             setpoints[k].velocity != unfiltered[k].velocity ||
                             setpoints[k].acceleration != unfiltered[k].acceleration;
        flight_log->control_tick(static_cast<int>(v), changed);
      }
      if (auto arrival = uavs[v].arrival()) {
        arrival->time = t;  // stamped by the mission's clock
        group.report(*arrival);
        if (flight_log) flight_log->arrived(static_cast<int>(v), t);
      }
    }
  }

  void sample() {
    const auto t0 = Clock::now();
    positions.resize(uavs.size());
    counted.resize(uavs.size());
    for (std::size_t i = 0; i < uavs.size(); ++i) {
      positions[i] = uavs[i].state().position;
      counted[i] = uavs[i].airborne() && !uavs[i].landing_or_landed() ? 1 : 0;
    }
    meter.sample(now(), positions, counted);
    if (flight_log)
      for (std::size_t i = 0; i < uavs.size(); ++i) flight_log->sample(static_cast<int>(i), now(), positions[i]);
    times.metrics += seconds_since(t0);
  }

  void step_once() {
    if (steps % kGroupPeriod == 0) group_tick();
    if (steps % kControlPeriod == 0) control_tick();
    const auto t0 = Clock::now();
    // Vehicles that are landing ignore set-points but still fly their descent. The controllers one by
    // one, then the physics of the whole fleet together, four vehicles at a time (the same result).
    batch_vehicles.clear();
    batch_quads.clear();
    batch_commands.clear();
    for (std::size_t k = 0; k < flying.size(); ++k) {
      auto& uav = uavs[flying[k]];
      if (!uav.begin_step(setpoints[k])) continue;
      auto& stack = uav.flight_stack();
      if (stack.physics_substeps() != 1) {
        stack.step_physics();
        stack.end_step();
        continue;
      }
      batch_vehicles.push_back(flying[k]);
      batch_quads.push_back(&stack.physics());
      batch_commands.push_back(&stack.rotor_command());
    }
    vehicle::step_quadcopters(batch_quads.data(), batch_commands.data(), batch_quads.size(),
                              control::FlightStack::step_seconds);
    for (const std::size_t v : batch_vehicles) uavs[v].end_step();
    times.dynamics += seconds_since(t0);
    if (!watch.idle()) {
      for (std::size_t k = 0; k < flying.size(); ++k) watch_positions[flying[k]] = uavs[flying[k]].state().position;
      watch.measure(watch_positions);
    }
    ++steps;
    if (steps % kSamplePeriod == 0) sample();
  }

  bool all_settled() const {
    const auto& rec = group.vehicles();
    for (std::size_t i = 0; i < uavs.size(); ++i)
      if (rec[i].status == VehicleStatus::free && uavs[i].distance_to_goal() > sc.vehicle.arrival_radius) return false;
    return true;
  }

  bool finished_now() const {
    const double t = now();
    if (duration) return t >= *duration - 1e-9;
    if (!source.exhausted()) return false;
    const auto& events = group.events();
    const bool all_done = std::all_of(events.begin(), events.end(), [](const group::EventRecord& e) { return e.done; });
    if (!all_done || t <= 0.0) {
      done_since.reset();
      return false;
    }
    if (!done_since) done_since = t;
    return (all_settled() && !group.recovering()) || t >= *done_since + kSettleCap;
  }

  void close() {
    if (closed) return;
    closed = true;
    group.close_open_events("the mission ended before its UAVs arrived");
  }
};

Mission::Mission(const Scenario& scenario, const MissionOptions& options)
    : impl_(std::make_unique<Impl>(scenario, options)) {}
Mission::~Mission() = default;

int Mission::submit_event(const Vec3& position, int uavs) {
  Impl& m = *impl_;
  Event probe;
  probe.position = position;
  probe.uavs = uavs;
  probe.time = m.now();
  if (uavs > m.fleet_size())
    throw MissionError(fmt::format("uavs: {} is above the fleet size {}", uavs, m.fleet_size()));
  if (auto reason = m.group.check(probe)) throw MissionError(fmt::format("position: {}", *reason));
  return m.add_event(position, uavs, m.now(), "external");
}

void Mission::set_failed(int vehicle, bool failed) {
  if (vehicle < 0 || vehicle >= impl_->fleet_size())
    throw MissionError(fmt::format("vehicle: no vehicle with index {}", vehicle));
  impl_->fail(static_cast<std::size_t>(vehicle), failed);
}

void Mission::advance(double seconds) {
  Impl& m = *impl_;
  const auto t0 = Clock::now();
  const auto n = static_cast<std::int64_t>(std::llround(seconds / control::FlightStack::step_seconds));
  for (std::int64_t k = 0; k < n && !m.closed; ++k) {
    m.step_once();
    if (m.steps % kGroupPeriod == 0 && m.finished_now()) m.close();
  }
  m.times.total += seconds_since(t0);
}

double Mission::time() const { return impl_->now(); }
bool Mission::finished() const { return impl_->closed; }
const Scenario& Mission::scenario() const { return impl_->sc; }
double Mission::coverage_bound() const { return impl_->group.coverage_bound(); }
const std::vector<TrajectorySample>& Mission::trajectory() const { return impl_->meter.trajectory(); }
const MissionOptions& Mission::options() const { return impl_->options; }

const std::vector<Flight>& Mission::flights() const {
  static const std::vector<Flight> none;
  return impl_->flight_log ? impl_->flight_log->flights() : none;
}

WaitModel Mission::wait_model() const {
  const Scenario& sc = impl_->sc;
  const auto config = individual::individual_config(sc.vehicle);
  WaitModel model;
  model.max_speed = sc.vehicle.max_speed;
  model.airframe_acceleration = control::FlightStack(config.params, config.gains).limits().max_horizontal_acceleration;
  model.follower_acceleration = config.follower.max_acceleration;
  model.arrival_radius = sc.vehicle.arrival_radius;
  return model;
}

WaitBreakdown Mission::wait_breakdown() const {
  std::vector<EventWait> waits;
  for (const auto& e : impl_->group.events()) waits.push_back({e.event.id, e.event.time, e.waiting_time});
  return break_down_waits(waits, flights(), wait_model());
}

BlockTimes Mission::block_times() const {
  BlockTimes t = impl_->times;
  const auto g = impl_->group.times();
  t.coverage = g.coverage;
  t.recoverage = g.recoverage;
  t.recoverage_calls = g.recoverage_calls;
  t.dispatch = g.dispatch;
  return t;
}

std::vector<VehicleView> Mission::vehicles() const {
  const Impl& m = *impl_;
  const auto& rec = m.group.vehicles();
  std::vector<VehicleView> out;
  for (std::size_t i = 0; i < m.uavs.size(); ++i) {
    const auto s = m.uavs[i].state();
    VehicleView v;
    v.id = m.uavs[i].id();
    v.position = s.position;
    v.velocity = s.velocity;
    v.status = rec[i].status;
    v.event = rec[i].event;
    v.path = m.uavs[i].remaining_path();
    v.goal = m.uavs[i].has_goal() ? m.uavs[i].goal().position : s.position;
    v.distance_flown = m.meter.distance_flown(i);
    out.push_back(std::move(v));
  }
  return out;
}

std::vector<EventView> Mission::events() const {
  const Impl& m = *impl_;
  std::vector<EventView> out;
  for (const auto& e : m.group.events()) {
    EventView v;
    v.id = e.event.id;
    v.time = e.event.time;
    v.position = e.event.position;
    v.uavs = e.event.uavs;
    for (int k : e.ever) v.vehicles.push_back(m.uavs[static_cast<std::size_t>(k)].id());
    v.served = e.served;
    v.done = e.done;
    v.rejected = e.rejected;
    v.reason = e.reason;
    v.waiting_time = e.waiting_time;
    v.source = m.event_sources[static_cast<std::size_t>(e.event.id)];
    out.push_back(std::move(v));
  }
  return out;
}

MissionMetrics Mission::metrics() const {
  const Impl& m = *impl_;
  MissionMetrics out;
  out.generated = static_cast<int>(m.group.events().size());
  std::vector<double> waits;
  for (const auto& e : m.group.events()) {
    if (e.served) {
      ++out.served;
      waits.push_back(*e.waiting_time);
    } else if (e.done) {
      ++out.unserved;
    }
  }
  out.queued = static_cast<int>(m.group.queued());
  const auto stats = waiting_stats(std::move(waits));
  out.mean_waiting_time = stats.mean;
  out.p95_waiting_time = stats.p95;
  out.min_separation = std::isfinite(m.meter.min_separation()) ? m.meter.min_separation() : 0.0;
  out.separation_violations = m.meter.separation_violations();
  // Exact wherever it is below separation + 1 cm (every pair that could come that near is measured at every
  // step); above that, the 50 Hz samples' minimum, which the steps between them cannot undercut by more.
  const double fine = std::min(m.watch.min_separation(), m.meter.min_separation());
  out.min_separation_1khz = std::isfinite(fine) ? fine : 0.0;
  out.separation_steps_below = m.watch.steps_below();
  out.distance_flown = m.meter.distance_flown();
  out.stalls = m.group.stalls().detected;
  out.stalls_resolved = m.group.stalls().resolved;
  out.stalls_respaced = m.group.stalls().respaced;
  out.stall_rejections = m.group.stalls().rejected;
  for (const auto& u : m.uavs) out.planning_failures += u.planning_failures();
  out.supervisor_holds = m.supervisor_holds;
  out.supervisor_landings = m.supervisor_landings;
  out.supervisor_cuts = m.supervisor_cuts;
  out.degraded_uavs = static_cast<int>(std::count(m.degraded.begin(), m.degraded.end(), 1));
  out.real_time_factor = m.times.total > 0.0 ? m.now() / m.times.total : 0.0;
  return out;
}

RegionsView Mission::regions() const {
  const Impl& m = *impl_;
  // Recomputed only when the Group System's regions changed.
  if (!m.regions_cached || m.regions_cache.version != m.group.regions_version()) {
    m.regions_cache = m.group.regions();
    m.regions_cached = true;
  }
  return m.regions_cache;
}

}  // namespace ef::sim
