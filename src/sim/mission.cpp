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
#include "individual/avoidance/avoidance_config.hpp"
#include "individual/control/flight_stack.hpp"
#include "sim/event_source.hpp"
#include "sim/fault_margin.hpp"
#include "sim/local_fleet.hpp"
#include "sim/separation_watch.hpp"

namespace ef::sim {

namespace {

constexpr int kGroupPeriod = 100;   // steps (ms): the Group System runs at 10 Hz
constexpr int kControlPeriod = kStepsPerControlPeriod;  // the path follower and avoidance at 100 Hz
constexpr int kSamplePeriod = 20;   // metrics and trajectory at 50 Hz (cli.md: at least 50 samples/s)
// step_period() steps a control period at once: samples and group ticks fall between periods, never in one.
static_assert(kSamplePeriod % kControlPeriod == 0 && kGroupPeriod % kControlPeriod == 0);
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
  g.threads = fleet_threads(options.threads, sc.vehicles.size());  // as many as step the fleet
  return g;
}


}  // namespace

struct Mission::Impl {
  Scenario sc;
  MissionOptions options;
  std::shared_ptr<const FreeSpace> space;  // the walls: the filter's wall barrier and the followers' clamp
  avoidance::AvoidanceConfig avoid;        // the safety filter's configuration (with the fault margin)
  group::GroupSystem group;
  std::unique_ptr<FleetLink> fleet;        // the Individual Systems, here or one process per UAV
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
  mutable std::shared_ptr<const RegionsView> regions_cache;

  // Scratch.
  PeriodReport period;                // the current control period's
  std::vector<Vec3> positions;
  std::vector<std::uint8_t> counted;
  std::vector<Vec3> watch_positions, watch_velocities;
  std::vector<Vec3> period_positions;  // step_period(): the flying vehicles' positions after each step
  std::vector<std::uint8_t> watch_counted;

  Impl(const Scenario& scenario, const MissionOptions& opts, std::unique_ptr<FleetLink> remote)
      : sc(scenario),
        options(opts),
        space(mission_space(sc)),
        avoid(mission_avoidance(sc)),
        group(sc, group_options(sc, opts, avoid)),
        fleet(remote ? std::move(remote) : std::make_unique<LocalFleet>(sc, space, avoid, opts.threads)),
        source(sc),
        meter(vehicle_starts(sc), sc.vehicle.separation, opts.record_trajectory),
        watch(sc.vehicle.separation, 30.0, kControlPeriod * control::FlightStack::step_seconds) {
    duration = options.duration ? options.duration : sc.duration;
    if (fleet->size() != sc.vehicles.size()) throw MissionError("the fleet link's vehicles are not the scenario's");
    const std::size_t n = fleet->size();
    failure_applied.assign(sc.failures.size(), false);
    link_restore.assign(n, std::nullopt);
    taken_down.assign(n, control::SupervisorVerdict::nominal);
    held.assign(n, 0);
    degraded.assign(n, 0);
    restart_pending.assign(n, 0);
    if (options.record_flights) flight_log.emplace(n);
    send(group.start(vehicle_states()));
  }

  double now() const { return static_cast<double>(steps) * control::FlightStack::step_seconds; }
  int fleet_size() const { return static_cast<int>(fleet->size()); }

  std::vector<VehicleState> vehicle_states() const {
    std::vector<VehicleState> out;
    out.reserve(fleet->size());
    for (std::size_t v = 0; v < fleet->size(); ++v) out.push_back(fleet->state(v));
    return out;
  }

  // The Group System's goals to the Individual Systems, which plan their paths.
  void send(const group::GroupOutput& output) {
    for (const Goal& goal : output.goals)
      if (auto outcome = fleet->set_goal(goal)) log_goal(*outcome);
  }

  // The flight log's record of a goal's outcome: a flight to an event's slot starts, or the one before
  // ends. A resend of the same slot (only where the UAV holds changed) is the same flight.
  void log_goal(GoalOutcome& outcome) {
    if (!flight_log || outcome.same_flight) return;
    const Goal& goal = outcome.goal;
    if (goal.kind == Goal::Kind::event && outcome.planned)
      flight_log->dispatched(goal.vehicle, goal.event, now(), outcome.from, goal.position, std::move(outcome.path));
    else
      flight_log->cancelled(goal.vehicle);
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
      fleet->land(v);
      return;
    }
    if (group.vehicles()[v].status != VehicleStatus::failed) return;
    // Still in the air (landing, or falling after a cut): it takes over where it is, with no jump. On the
    // ground: a take-off to the altitude, once nothing is near its hover point.
    const bool in_air = fleet->airborne(v);
    if (!in_air && !clear_above(v)) {
      restart_pending[v] = 1;
      return;
    }
    restart_pending[v] = 0;
    group.set_failed(static_cast<int>(v), false);
    if (flight_log) flight_log->cancelled(static_cast<int>(v));
    taken_down[v] = control::SupervisorVerdict::nominal;
    fleet->restart(v, in_air ? fleet->state(v).position.z() : sc.domain.altitude);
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
        fleet->set_link(v, false);
        if (f.duration) link_restore[v] = t + *f.duration;
        break;
      case FailureKind::rotor:
        fleet->set_rotor_efficiency(v, f.rotor, f.efficiency);
        break;
    }
  }

  // Nothing airborne near the point above a landed vehicle where its take-off puts it (restart() places it
  // there hovering): twice the filter's safety distance, so that it is not born inside a neighbour's.
  bool clear_above(std::size_t v) const {
    Vec3 p = fleet->state(v).position;
    p[2] = sc.domain.altitude;
    const double clear = 2.0 * avoid.safety_distance();
    for (std::size_t i = 0; i < fleet->size(); ++i)
      if (i != v && fleet->airborne(i) && (fleet->state(i).position - p).norm() < clear) return false;
    return true;
  }

  // What the vehicles' supervisors decided since the last tick. A watchdog landing, a tumble cut or a
  // degraded vehicle is a failure to the Group System (its work is handed on); a vehicle the watchdog
  // landed is free again once it is down and its link is back.
  void supervise(double t) {
    for (std::size_t v = 0; v < fleet->size(); ++v) {
      if (link_restore[v] && t >= *link_restore[v] - 1e-9) {
        fleet->set_link(v, true);
        link_restore[v].reset();
      }
      const auto verdict = fleet->verdict(v);
      // A degraded vehicle cannot fly what it is asked (it would hold its event's slot and never arrive):
      // it lands, and its work is handed on.
      if (fleet->degraded(v) && !degraded[v]) {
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
      if (taken_down[v] == control::SupervisorVerdict::landing && fleet->link_up(v)) restart_pending[v] = 1;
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
    const std::size_t n = fleet->size();
    watch_positions.resize(n);
    watch_velocities.resize(n);
    watch_counted.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const VehicleState s = fleet->state(i);
      watch_positions[i] = s.position;
      watch_velocities[i] = s.velocity;
      watch_counted[i] = fleet->airborne(i) && !fleet->landing_or_landed(i) ? 1 : 0;
    }
    watch.list_pairs(watch_positions, watch_velocities, watch_counted);
    const double t = now();
    fleet->begin_period(t, period);
    for (GoalOutcome& outcome : period.goals) log_goal(outcome);
    auto arrival = period.arrivals.begin();
    for (std::size_t k = 0; k < period.flying.size(); ++k) {
      const std::size_t v = period.flying[k];
      meter.moved(v, watch_positions[v]);  // the true path
      if (flight_log) flight_log->control_tick(static_cast<int>(v), period.changed[k] != 0);
      if (arrival != period.arrivals.end() && arrival->vehicle == static_cast<int>(v)) {
        group.report(*arrival);
        if (flight_log) flight_log->arrived(static_cast<int>(v), t);
        ++arrival;
      }
    }
  }

  void sample() {
    const auto t0 = Clock::now();
    positions.resize(fleet->size());
    counted.resize(fleet->size());
    for (std::size_t i = 0; i < fleet->size(); ++i) {
      positions[i] = fleet->state(i).position;
      counted[i] = fleet->airborne(i) && !fleet->landing_or_landed(i) ? 1 : 0;
    }
    meter.sample(now(), positions, counted);
    if (flight_log)
      for (std::size_t i = 0; i < fleet->size(); ++i) flight_log->sample(static_cast<int>(i), now(), positions[i]);
    times.metrics += seconds_since(t0);
  }

  void step_once() {
    if (steps % kGroupPeriod == 0) group_tick();
    if (steps % kControlPeriod == 0) control_tick();
    const auto t0 = Clock::now();
    fleet->step();
    times.dynamics += seconds_since(t0);
    if (!watch.idle()) {
      for (const std::size_t v : period.flying) watch_positions[v] = fleet->position(v);
      watch.measure(watch_positions);
    }
    ++steps;
    if (steps % kSamplePeriod == 0) sample();
  }

  // A whole control period (steps is at a period's start): the same as kControlPeriod calls of
  // step_once(), with the fleet's steps in one call, so that each vehicle can be stepped through the period
  // on its own (sim/local_fleet.hpp). Nothing between two steps of a period reaches a vehicle: the
  // separation watch only reads the positions, and the samples fall at the period's end.
  void step_period() {
    if (steps % kGroupPeriod == 0) group_tick();
    control_tick();
    const bool watching = !watch.idle();  // its pairs are listed at the control tick
    const auto t0 = Clock::now();
    fleet->step_period(kControlPeriod, period.flying, watching ? &period_positions : nullptr);
    times.dynamics += seconds_since(t0);
    const std::size_t n = period.flying.size();
    for (int s = 0; s < kControlPeriod; ++s) {
      if (watching) {
        const Vec3* after = period_positions.data() + static_cast<std::size_t>(s) * n;
        for (std::size_t k = 0; k < n; ++k) watch_positions[period.flying[k]] = after[k];
        watch.measure(watch_positions);
      }
      ++steps;
      if (steps % kSamplePeriod == 0) sample();
    }
  }

  bool all_settled() const {
    const auto& rec = group.vehicles();
    for (std::size_t i = 0; i < fleet->size(); ++i)
      if (rec[i].status == VehicleStatus::free && fleet->distance_to_goal(i) > sc.vehicle.arrival_radius) return false;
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
    : impl_(std::make_unique<Impl>(scenario, options, nullptr)) {}
Mission::Mission(const Scenario& scenario, const MissionOptions& options, std::unique_ptr<FleetLink> fleet)
    : impl_(std::make_unique<Impl>(scenario, options, std::move(fleet))) {}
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
  for (std::int64_t k = 0; k < n && !m.closed;) {
    // Whole control periods where they fit (the same steps, faster), single steps where they do not.
    if (m.steps % kControlPeriod == 0 && n - k >= kControlPeriod) {
      m.step_period();
      k += kControlPeriod;
    } else {
      m.step_once();
      ++k;
    }
    if (m.steps % kGroupPeriod == 0 && m.finished_now()) m.close();  // periods never straddle a group tick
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
  model.follower_speed_up = config.follower.speed_up;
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
  const LinkTimes link = impl_->fleet->times();
  t.following = link.following;
  t.avoidance = link.avoidance;
  t.planning = link.planning;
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
  for (std::size_t i = 0; i < m.fleet->size(); ++i) {
    const auto s = m.fleet->state(i);
    VehicleView v;
    v.id = m.fleet->id(i);
    v.position = s.position;
    v.velocity = s.velocity;
    v.status = rec[i].status;
    v.event = rec[i].event;
    v.path = m.fleet->remaining_path(i);
    v.goal = m.fleet->has_goal(i) ? m.fleet->goal(i).position : s.position;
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
    for (int k : e.ever) v.vehicles.push_back(m.fleet->id(static_cast<std::size_t>(k)));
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
  out.stalls_sequenced = m.group.stalls().sequenced;
  out.stalls_yielded = m.group.stalls().yielded;
  out.stall_rejections = m.group.stalls().rejected;
  for (std::size_t i = 0; i < m.fleet->size(); ++i) out.planning_failures += m.fleet->planning_failures(i);
  out.supervisor_holds = m.supervisor_holds;
  out.supervisor_landings = m.supervisor_landings;
  out.supervisor_cuts = m.supervisor_cuts;
  out.degraded_uavs = static_cast<int>(std::count(m.degraded.begin(), m.degraded.end(), 1));
  out.real_time_factor = m.times.total > 0.0 ? m.now() / m.times.total : 0.0;
  return out;
}

RegionsView Mission::regions() const { return *shared_regions(); }

std::shared_ptr<const RegionsView> Mission::shared_regions() const {
  const Impl& m = *impl_;
  // Recomputed only when the Group System's regions changed.
  if (!m.regions_cache || m.regions_cache->version != m.group.regions_version())
    m.regions_cache = std::make_shared<const RegionsView>(m.group.regions());
  return m.regions_cache;
}

std::uint64_t Mission::regions_version() const { return impl_->group.regions_version(); }

}  // namespace ef::sim
