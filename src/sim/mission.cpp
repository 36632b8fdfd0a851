// The mission simulation (see mission.hpp). One clock, in 1 ms steps, drives it all:
//   every 100 ms  the Group System: failures, new events, service ends, Event Handling, re-coverage;
//   every 10 ms   each Individual System's path follower, then the safety filter across the fleet;
//   every 1 ms    each flight stack (PID cascade + quadcopter dynamics);
//   every 20 ms   the metrics (separation) and the 50 Hz trajectory samples.
// The Group System and the Individual Systems meet only through messages.hpp's value types: Event in,
// Assignment and Goal out to the vehicles, VehicleState back, plus arrival reports.
#include "sim/mission.hpp"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/messages.hpp"
#include "core/rng.hpp"
#include "group/coverage/coverage_cost.hpp"
#include "group/coverage/coverage_problem.hpp"
#include "group/coverage/optimiser.hpp"
#include "group/dispatch/assignment.hpp"
#include "group/dispatch/event_handling.hpp"
#include "group/dispatch/slots.hpp"
#include "individual/planning/travel_field.hpp"
#include "individual/avoidance/safety_filter.hpp"
#include "individual/planning/grid_planner.hpp"
#include "sim/individual_system.hpp"
#include "sim/recoverage.hpp"

namespace ef::sim {

const char* to_string(VehicleStatus status) {
  switch (status) {
    case VehicleStatus::free: return "free";
    case VehicleStatus::assigned: return "assigned";
    case VehicleStatus::serving: return "serving";
    case VehicleStatus::failed: return "failed";
  }
  return "free";
}

namespace {

constexpr int kGroupPeriod = 100;    // steps (ms): the Group System runs at 10 Hz
constexpr int kControlPeriod = 10;   // the path follower and avoidance at 100 Hz (the position loop's rate)
constexpr int kSamplePeriod = 20;    // metrics and trajectory at 50 Hz (cli.md: at least 50 samples/s)
constexpr int kDescentBatch = 4;     // coverage iterations per group tick, so re-coverage never stalls the clock
constexpr int kMaxBatches = 4;       // then the targets are final until the free set changes again
constexpr double kIdleCap = 600.0;   // without a duration: stop this long after the last event appeared

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// A future event from the scenario (scripted or Poisson), before it appears.
struct PlannedEvent {
  double time = 0.0;
  Vec3 position = Vec3::Zero();
  int uavs = 1;
  std::string source;
  int order = 0;  // tie-break among equal times
};

// A point drawn from a demand entry's density (scenario.md, "Discretisation": uniform or a Gaussian
// mixture), restricted to the free part of the domain by redrawing.
Vec3 draw_position(const Scenario& sc, const Density& density, Rng& rng) {
  const Grid& grid = sc.grid;
  Vec3 p = Vec3::Zero();
  double total_weight = 0.0;
  for (const auto& g : density.gaussians) total_weight += g.weight;
  for (int attempt = 0; attempt < 1000; ++attempt) {
    p = Vec3::Zero();
    if (density.uniform || density.gaussians.empty() || !(total_weight > 0.0)) {
      for (int d = 0; d < grid.dims(); ++d)
        p[d] = rng.uniform(grid.lo()[static_cast<std::size_t>(d)], grid.hi()[static_cast<std::size_t>(d)]);
    } else {
      double pick = rng.uniform() * total_weight;
      std::size_t k = 0;
      while (k + 1 < density.gaussians.size() && pick >= density.gaussians[k].weight) {
        pick -= density.gaussians[k].weight;
        ++k;
      }
      const Gaussian& g = density.gaussians[k];
      for (int d = 0; d < grid.dims(); ++d) p[d] = g.mean[d] + g.sigma[d] * rng.normal();
    }
    if (sc.is_free(p)) return p;
  }
  return p;  // no free draw: the event is rejected as outside the domain or blocked, and counted
}

std::vector<PlannedEvent> planned_events(const Scenario& sc) {
  std::vector<PlannedEvent> out;
  int order = 0;
  for (const auto& e : sc.scripted_events) out.push_back({e.time, e.position, e.uavs, "scripted", order++});
  if (sc.poisson_until) {
    for (std::size_t k = 0; k < sc.demand.size(); ++k) {
      const DemandEntry& entry = sc.demand[k];
      if (!(entry.rate > 0.0)) continue;
      Rng rng = Rng(sc.seed).split(0x5EED0000u + k);
      double t = 0.0;
      for (;;) {
        t += rng.exponential(entry.rate);
        if (t > *sc.poisson_until) break;
        out.push_back({t, draw_position(sc, entry.density, rng), entry.uavs, "poisson", order++});
      }
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const PlannedEvent& a, const PlannedEvent& b) {
    return a.time < b.time || (a.time == b.time && a.order < b.order);
  });
  return out;
}

struct EventRecord {
  Event event;
  std::string source;
  std::vector<int> holders;        // vehicles currently on it
  std::vector<int> arrived;        // those of them that have arrived
  std::vector<int> ever;           // every vehicle that was ever sent to it, in order
  bool served = false, done = false, rejected = false;
  std::string reason;
  std::optional<double> waiting_time;
  double served_at = 0.0;
};

struct UavRecord {
  VehicleStatus status = VehicleStatus::free;
  int event = -1;
  bool has_raw_target = false;
  Vec3 raw_target = Vec3::Zero();     // the optimiser's position for this UAV (warm start), domain coords
  Vec3 cover_target = Vec3::Zero();   // what it flies to as a free UAV (separated), domain coords
  bool has_cover_target = false;
  Vec3 initial_target = Vec3::Zero(); // the first coverage position (policy static)
  double distance_flown = 0.0;
  Vec3 last_position = Vec3::Zero();
  Vec3 progress_position = Vec3::Zero();  // where it was at the last stuck check
  double progress_distance = 0.0;         // its distance to the goal then
};

}  // namespace

struct Mission::Impl {
  Scenario sc;
  MissionOptions options;
  std::vector<IndividualSystem> uavs;
  std::vector<UavRecord> rec;
  planning::GridPlanner planner;
  dispatch::EventHandling handling;
  SafetyFilter filter;
  std::vector<PlannedEvent> future;
  std::size_t next_future = 0;
  std::vector<EventRecord> events;
  std::vector<bool> failure_applied;
  std::int64_t steps = 0;
  bool closed = false;
  double last_appearance = 0.0;
  std::optional<double> duration;

  // Coverage.
  coverage::CoverageProblem full_problem;      // every level, the scenario's cost
  coverage::CoverageProblem coarse_problem;    // the same on the re-coverage grid (see coarsen)
  coverage::CoverageProblem lloyd_problem;     // one level: the summed demand (re-coverage grid)
  std::vector<std::optional<coverage::CoverageProblem>> level_problems;  // paper: levels <= L
  bool free_changed = true;
  bool descent_active = false;
  int descent_batches = 0;
  std::vector<int> descent_vehicles;
  std::vector<Vec3> descent_positions;
  int current_levels = 0;
  std::uint64_t regions_version = 0;
  double bound = 0.0;
  mutable RegionsView regions_cache;
  mutable bool regions_cached = false;

  // Metrics.
  double min_separation = std::numeric_limits<double>::infinity();
  int separation_violations = 0;
  std::vector<TrajectorySample> trajectory;
  BlockTimes times;

  // Scratch.
  std::vector<VehicleState> states;
  std::vector<Setpoint> setpoints;
  std::vector<std::uint8_t> passive;  // per flying UAV: landing (ignores its set-point)
  std::vector<std::size_t> flying;

  Impl(const Scenario& scenario, const MissionOptions& opts)
      : sc(scenario),
        options(opts),
        planner(sc.grid),
        handling(sc.grid, dispatch::DispatchConfig{sc.vehicle.separation, sc.vehicle.max_speed,
                                                   opts.hold_partial ? dispatch::QueuePolicy::hold
                                                                     : dispatch::QueuePolicy::wait}),
        filter(avoidance_config(sc.vehicle)) {
    duration = options.duration ? options.duration : sc.duration;
    uavs.reserve(sc.vehicles.size());
    rec.resize(sc.vehicles.size());
    for (std::size_t i = 0; i < sc.vehicles.size(); ++i) {
      const Vec3 start = to_flight(sc, sc.vehicles[i].start);
      uavs.emplace_back(sc.vehicles[i].id, sc, start);
      rec[i].last_position = start;
    }
    failure_applied.assign(sc.failures.size(), false);
    future = planned_events(sc);
    full_problem = coverage::make_coverage_problem(sc);
    coarse_problem = coarsen(full_problem, kRecoverageCells);
    lloyd_problem = coarse_problem;
    if (coarse_problem.levels() > 1) {
      std::vector<double> sum(coarse_problem.grid.size(), 0.0);
      for (const auto& level : coarse_problem.density)
        for (std::size_t j = 0; j < sum.size(); ++j) sum[j] += level[j];
      lloyd_problem.density = {sum};
    }
    level_problems.resize(static_cast<std::size_t>(full_problem.levels()) + 1);
    initial_coverage();
  }

  double now() const { return static_cast<double>(steps) * control::FlightStack::step_seconds; }
  int fleet_size() const { return static_cast<int>(uavs.size()); }
  int active_count() const {
    int k = 0;
    for (const auto& r : rec) k += r.status != VehicleStatus::failed ? 1 : 0;
    return k;
  }

  // ---- Coverage module -------------------------------------------------------------------------

  // The problem the free UAVs solve: paper = the levels they can serve (ERRATA note 9), lloyd = one
  // density of the summed demand, both with the free UAVs' speeds for travel_time.
  coverage::CoverageProblem problem_for(const std::vector<int>& free) {
    coverage::CoverageProblem p;
    if (options.policy == CoveragePolicy::lloyd) {
      p = lloyd_problem;
    } else {
      const int levels = std::clamp(static_cast<int>(free.size()), 1, std::max(1, full_problem.levels()));
      auto& cached = level_problems[static_cast<std::size_t>(levels)];
      if (!cached) cached = coverage::restrict_levels(coarse_problem, levels);
      p = *cached;
    }
    if (p.cost == CostKind::travel_time) {
      p.speeds.clear();
      for (int v : free) p.speeds.push_back(sc.vehicles[static_cast<std::size_t>(v)].speed);
    } else {
      p.speeds.clear();
    }
    return p;
  }

  void initial_coverage() {
    const auto t0 = Clock::now();
    std::vector<int> all(uavs.size());
    std::iota(all.begin(), all.end(), 0);
    std::vector<Vec3> starts;
    for (const auto& v : sc.vehicles) starts.push_back(to_domain(sc, v.start));
    coverage::OptimiserOptions opt;
    opt.max_iterations = uavs.size() <= 20 ? 300 : 100;
    opt.starts = uavs.size() <= 12 ? 4 : 1;
    opt.seed = sc.seed;
    opt.tolerance = 1e-7;
    // The first coverage positions of the paper's multi-density problem (policy static keeps them).
    const CoveragePolicy policy = options.policy;
    options.policy = CoveragePolicy::paper;
    const auto paper_problem = problem_for(all);
    options.policy = policy;
    const auto paper = coverage::optimise_coverage(paper_problem, starts, opt);
    for (std::size_t i = 0; i < uavs.size(); ++i) rec[i].initial_target = paper.positions[i];
    // The coverage bound: travel-time cost at the optimum, per unit of event rate.
    // Descended on the re-coverage grid, then evaluated on the scenario's grid.
    coverage::CoverageProblem travel = coarse_problem;
    travel.cost = CostKind::travel_time;
    travel.speeds.assign(uavs.size(), sc.vehicle.max_speed);
    coverage::OptimiserOptions tight = opt;
    tight.starts = 1;
    tight.max_iterations = 30;
    const auto best = coverage::descend_coverage(travel, paper.positions, tight);
    coverage::CoverageProblem travel_fine = full_problem;
    travel_fine.cost = CostKind::travel_time;
    travel_fine.speeds.assign(uavs.size(), sc.vehicle.max_speed);
    const double mass = travel_fine.total_mass();
    bound = mass > 0.0 ? coverage::coverage_cost(travel_fine, best.positions) / mass : 0.0;
    times.coverage += seconds_since(t0);
    if (options.policy == CoveragePolicy::lloyd) {
      const auto lloyd = coverage::optimise_coverage(problem_for(all), starts, opt);
      apply_targets(all, lloyd.positions);
    } else {
      apply_targets(all, paper.positions);
    }
    current_levels = problem_for(all).levels();
    free_changed = false;
    descent_active = false;
  }

  std::vector<int> free_vehicles() const {
    std::vector<int> out;
    for (std::size_t i = 0; i < rec.size(); ++i)
      if (rec[i].status == VehicleStatus::free) out.push_back(static_cast<int>(i));
    return out;
  }

  void start_recoverage() {
    free_changed = false;
    descent_active = false;
    const auto free = free_vehicles();
    if (free.empty()) {
      ++regions_version;
      regions_cached = false;
      return;
    }
    if (options.policy == CoveragePolicy::static_) {
      std::vector<Vec3> targets;
      for (int v : free) targets.push_back(rec[static_cast<std::size_t>(v)].initial_target);
      current_levels = problem_for(free).levels();
      apply_targets(free, targets, /*reassign=*/false);
      return;
    }
    // Warm start: every UAV that was free keeps its last optimiser position; a newly freed one starts
    // where it is.
    descent_vehicles = free;
    descent_positions.clear();
    for (int v : free) {
      const auto& r = rec[static_cast<std::size_t>(v)];
      descent_positions.push_back(r.has_raw_target ? r.raw_target
                                                   : to_domain(sc, uavs[static_cast<std::size_t>(v)].state().position));
    }
    descent_batches = 0;
    descent_active = true;
    continue_recoverage();
  }

  void continue_recoverage() {
    const auto t0 = Clock::now();
    const auto problem = problem_for(descent_vehicles);
    current_levels = problem.levels();
    coverage::OptimiserOptions opt;
    opt.max_iterations = kDescentBatch;
    opt.starts = 1;
    opt.tolerance = 1e-4;
    const auto result = coverage::descend_coverage(problem, descent_positions, opt);
    descent_positions = result.positions;
    ++descent_batches;
    ++times.recoverage_calls;
    descent_active = !result.converged && descent_batches < kMaxBatches;
    const double spent = seconds_since(t0);
    times.coverage += spent;
    times.recoverage += spent;
    apply_targets(descent_vehicles, descent_positions);
  }

  // How far apart coverage targets are kept (ERRATA note 8 asks for at least vehicle.separation). The
  // safety filter's passing layer slows every pair whose references come within its pass_range to
  // pass_speed (src/individual/avoidance/safety_filter.hpp), so free UAVs parked closer than that would
  // crawl at pass_speed whenever they leave together for the same event, and drift while they hover.
  // Measured on scenarios/multi-uav.yaml (docs/mission.md): two UAVs dispatched from targets 0.55 m apart
  // flew 2.8 m at 0.28 m/s. The targets are therefore kept a pass_range apart.
  double target_spacing() const {
    return std::max(sc.vehicle.separation, filter.config().pass_range);
  }

  // Separates the targets (ERRATA note 8), assigns them to the free UAVs so that the longest flight is
  // as short as possible, and sends the goals that changed.
  void apply_targets(const std::vector<int>& free, const std::vector<Vec3>& raw, bool reassign = true) {
    const auto t0 = Clock::now();
    std::vector<Vec3> fixed;
    for (std::size_t i = 0; i < rec.size(); ++i)
      if (rec[i].status == VehicleStatus::assigned || rec[i].status == VehicleStatus::serving)
        fixed.push_back(to_domain(sc, uavs[i].goal().position));
    const auto targets = dispatch::resolve_separation(raw, fixed, target_spacing(), sc.grid);
    std::vector<int> target_of(free.size());
    std::iota(target_of.begin(), target_of.end(), 0);
    bool uniform_speed = true;
    for (const auto& v : sc.vehicles) uniform_speed = uniform_speed && v.speed == sc.vehicles[0].speed;
    if (reassign && (sc.cost == CostKind::squared || uniform_speed) && free.size() > 1) {
      const bool open = sc.grid.free_count() == sc.grid.size();
      std::vector<std::vector<double>> cost(free.size(), std::vector<double>(targets.size()));
      if (open) {
        for (std::size_t r = 0; r < free.size(); ++r) {
          const Vec3 here = to_domain(sc, uavs[static_cast<std::size_t>(free[r])].state().position);
          for (std::size_t c = 0; c < targets.size(); ++c) cost[r][c] = (targets[c] - here).norm();
        }
      } else {
        dispatch::TravelField field(sc.grid);
        std::vector<std::size_t> cells;
        for (int v : free)
          cells.push_back(field.nearest_free_cell(to_domain(sc, uavs[static_cast<std::size_t>(v)].state().position)));
        for (std::size_t c = 0; c < targets.size(); ++c) {
          const auto& d = field.compute(targets[c]);
          for (std::size_t r = 0; r < free.size(); ++r) cost[r][c] = d[cells[r]];
        }
      }
      const auto result = dispatch::bottleneck_assignment(cost);
      if (result.feasible)
        for (std::size_t c = 0; c < targets.size(); ++c) target_of[static_cast<std::size_t>(result.row_of[c])] = static_cast<int>(c);
    }
    times.coverage += seconds_since(t0);
    for (std::size_t r = 0; r < free.size(); ++r) {
      const std::size_t v = static_cast<std::size_t>(free[r]);
      const std::size_t c = static_cast<std::size_t>(target_of[r]);
      auto& u = rec[v];
      const bool moved = !u.has_cover_target || (targets[c] - u.cover_target).norm() > 0.5 * sc.vehicle.arrival_radius;
      u.raw_target = raw[c];
      u.has_raw_target = true;
      u.cover_target = targets[c];
      u.has_cover_target = true;
      const bool goal_differs = !uavs[v].has_goal() || uavs[v].goal().kind != Goal::Kind::coverage;
      if (moved || goal_differs) send_goal(v, Goal{static_cast<int>(v), to_flight(sc, targets[c]), Goal::Kind::coverage, -1});
    }
    // After reassignment the warm start follows the vehicle that now owns each position.
    if (descent_active || !descent_vehicles.empty()) {
      descent_vehicles = free;
      descent_positions.assign(free.size(), Vec3::Zero());
      for (std::size_t r = 0; r < free.size(); ++r) descent_positions[r] = rec[static_cast<std::size_t>(free[r])].raw_target;
    }
    ++regions_version;
    regions_cached = false;
  }

  void send_goal(std::size_t v, const Goal& goal) {
    const auto t0 = Clock::now();
    uavs[v].set_goal(goal, planner);
    times.planning += seconds_since(t0);
  }

  // ---- Event Handling and the group tick ---------------------------------------------------------

  int add_event(const Vec3& position, int uavs_needed, double time, const std::string& source) {
    EventRecord r;
    r.event.id = static_cast<int>(events.size());
    r.event.time = time;
    r.event.position = position;
    r.event.uavs = uavs_needed;
    r.source = source;
    last_appearance = std::max(last_appearance, time);
    events.push_back(r);
    EventRecord& e = events.back();
    if (auto reason = handling.submit(e.event, active_count())) {
      e.rejected = true;
      e.done = true;
      e.reason = *reason;
    }
    return e.event.id;
  }

  void release(std::size_t v) {
    rec[v].status = VehicleStatus::free;
    rec[v].event = -1;
    rec[v].has_raw_target = false;  // it starts its coverage descent where it is
    rec[v].has_cover_target = false;
    free_changed = true;
  }

  void fail(std::size_t v, bool failed) {
    auto& r = rec[v];
    if (failed) {
      if (r.status == VehicleStatus::failed) return;
      if (r.event >= 0) {
        EventRecord& e = events[static_cast<std::size_t>(r.event)];
        std::erase(e.holders, static_cast<int>(v));
        std::erase(e.arrived, static_cast<int>(v));
        if (!e.served && !e.done) handling.reopen(e.event.id, static_cast<int>(v));
      }
      r.status = VehicleStatus::failed;
      r.event = -1;
      r.has_raw_target = r.has_cover_target = false;
      uavs[v].land();
      free_changed = true;
    } else {
      if (r.status != VehicleStatus::failed) return;
      uavs[v].restart(sc.domain.altitude);
      r.status = VehicleStatus::free;
      free_changed = true;
    }
  }

  void group_tick() {
    const double t = now();
    for (std::size_t k = 0; k < sc.failures.size(); ++k) {
      if (failure_applied[k] || sc.failures[k].time > t) continue;
      failure_applied[k] = true;
      const int v = sc.vehicle_index(sc.failures[k].vehicle);
      if (v >= 0) fail(static_cast<std::size_t>(v), true);
    }
    while (next_future < future.size() && future[next_future].time <= t) {
      const auto& f = future[next_future++];
      if (duration && f.time > *duration) continue;
      add_event(f.position, f.uavs, f.time, f.source);
    }
    for (auto& e : events) {
      if (!e.served || e.done || t < e.served_at + sc.service_time) continue;
      e.done = true;
      for (int v : e.holders) release(static_cast<std::size_t>(v));
    }
    // Event Handling.
    const auto t0 = Clock::now();
    dispatch::FleetStatus fleet;
    for (std::size_t i = 0; i < uavs.size(); ++i) {
      fleet.positions.push_back(to_domain(sc, uavs[i].state().position));
      fleet.free.push_back(rec[i].status == VehicleStatus::free);
      fleet.active.push_back(rec[i].status != VehicleStatus::failed);
    }
    auto outcome = handling.dispatch(fleet);
    times.dispatch += seconds_since(t0);
    for (const auto& [id, reason] : outcome.rejected) {
      EventRecord& e = events[static_cast<std::size_t>(id)];
      e.rejected = true;
      e.done = true;
      e.reason = reason;
      for (int v : e.holders) release(static_cast<std::size_t>(v));
      e.holders.clear();
    }
    for (const Assignment& a : outcome.assignments) {
      EventRecord& e = events[static_cast<std::size_t>(a.event)];
      for (std::size_t k = 0; k < a.vehicles.size(); ++k) {
        const std::size_t v = static_cast<std::size_t>(a.vehicles[k]);
        rec[v].status = VehicleStatus::assigned;
        rec[v].event = a.event;
        e.holders.push_back(a.vehicles[k]);
        e.ever.push_back(a.vehicles[k]);
        send_goal(v, Goal{a.vehicles[k], to_flight(sc, a.slots[k]), Goal::Kind::event, a.event});
      }
      free_changed = true;
    }
    if (free_changed)
      start_recoverage();
    else if (descent_active)
      continue_recoverage();
  }

  // ---- The clock ---------------------------------------------------------------------------------

  void control_tick() {
    flying.clear();
    for (std::size_t i = 0; i < uavs.size(); ++i)
      if (uavs[i].airborne()) flying.push_back(i);
    states.resize(flying.size());
    setpoints.resize(flying.size());
    passive.resize(flying.size());
    auto t0 = Clock::now();
    for (std::size_t k = 0; k < flying.size(); ++k) {
      states[k] = uavs[flying[k]].state();
      setpoints[k] = uavs[flying[k]].control();
      // A landing UAV flies its descent whatever it is told: its neighbours keep the distance alone.
      passive[k] = uavs[flying[k]].landing_or_landed() ? 1 : 0;
    }
    times.following += seconds_since(t0);
    t0 = Clock::now();
    filter.filter(states, setpoints, passive);
    times.avoidance += seconds_since(t0);
    const double t = now();
    for (std::size_t k = 0; k < flying.size(); ++k) {
      const std::size_t v = flying[k];
      auto& r = rec[v];
      r.distance_flown += (states[k].position - r.last_position).norm();
      r.last_position = states[k].position;
      if (r.status != VehicleStatus::assigned) continue;
      if (uavs[v].distance_to_goal() > sc.vehicle.arrival_radius) continue;
      // Arrival report: this UAV is at its slot.
      r.status = VehicleStatus::serving;
      EventRecord& e = events[static_cast<std::size_t>(r.event)];
      e.arrived.push_back(static_cast<int>(v));
      if (!e.served && static_cast<int>(e.arrived.size()) >= e.event.uavs) {
        e.served = true;
        e.served_at = t;
        e.waiting_time = t - e.event.time;
      }
    }
  }

  void sample() {
    const auto t0 = Clock::now();
    const double t = now();
    for (std::size_t i = 0; i < uavs.size(); ++i) {
      if (!uavs[i].airborne() || uavs[i].landing_or_landed()) continue;
      const Vec3 pi = uavs[i].state().position;
      for (std::size_t j = i + 1; j < uavs.size(); ++j) {
        if (!uavs[j].airborne() || uavs[j].landing_or_landed()) continue;
        const double d = (pi - uavs[j].state().position).norm();
        min_separation = std::min(min_separation, d);
        if (d < sc.vehicle.separation) ++separation_violations;
      }
    }
    if (options.record_trajectory)
      for (std::size_t i = 0; i < uavs.size(); ++i) trajectory.push_back({t, static_cast<int>(i), uavs[i].state().position});
    times.metrics += seconds_since(t0);
  }

  void step_once() {
    if (steps % kGroupPeriod == 0) group_tick();
    if (steps % kControlPeriod == 0) control_tick();
    const auto t0 = Clock::now();
    for (std::size_t k = 0; k < flying.size(); ++k) uavs[flying[k]].step(setpoints[k]);
    // Vehicles that are landing ignore set-points but still fly their descent.
    times.dynamics += seconds_since(t0);
    ++steps;
    if (steps % kSamplePeriod == 0) sample();
  }

  bool all_settled() const {
    for (std::size_t i = 0; i < uavs.size(); ++i)
      if (rec[i].status == VehicleStatus::free && uavs[i].distance_to_goal() > sc.vehicle.arrival_radius) return false;
    return true;
  }

  bool finished_now() const {
    const double t = now();
    if (duration) return t >= *duration - 1e-9;
    if (next_future < future.size()) return false;
    const bool all_done = std::all_of(events.begin(), events.end(), [](const EventRecord& e) { return e.done; });
    if (all_done && all_settled() && !descent_active && t > 0.0) return true;
    return t >= last_appearance + kIdleCap;
  }

  void close() {
    if (closed) return;
    closed = true;
    for (auto& e : events) {
      if (e.done || e.served) continue;
      e.done = true;
      e.reason = "the mission ended before its UAVs arrived";
    }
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
    throw InputError(fmt::format("uavs: {} is above the fleet size {}", uavs, m.fleet_size()));
  if (auto reason = m.handling.check(probe, m.active_count())) throw InputError(fmt::format("position: {}", *reason));
  return m.add_event(position, uavs, m.now(), "external");
}

void Mission::set_failed(int vehicle, bool failed) {
  if (vehicle < 0 || vehicle >= impl_->fleet_size())
    throw InputError(fmt::format("vehicle: no vehicle with index {}", vehicle));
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
double Mission::coverage_bound() const { return impl_->bound; }
const std::vector<TrajectorySample>& Mission::trajectory() const { return impl_->trajectory; }
BlockTimes Mission::block_times() const { return impl_->times; }
const MissionOptions& Mission::options() const { return impl_->options; }

std::vector<VehicleView> Mission::vehicles() const {
  const Impl& m = *impl_;
  std::vector<VehicleView> out;
  for (std::size_t i = 0; i < m.uavs.size(); ++i) {
    const auto s = m.uavs[i].state();
    VehicleView v;
    v.id = m.uavs[i].id();
    v.position = s.position;
    v.velocity = s.velocity;
    v.status = m.rec[i].status;
    v.event = m.rec[i].event;
    v.path = m.uavs[i].remaining_path();
    v.goal = m.uavs[i].has_goal() ? m.uavs[i].goal().position : s.position;
    v.distance_flown = m.rec[i].distance_flown;
    out.push_back(std::move(v));
  }
  return out;
}

std::vector<EventView> Mission::events() const {
  const Impl& m = *impl_;
  std::vector<EventView> out;
  for (const auto& e : m.events) {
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
    v.source = e.source;
    out.push_back(std::move(v));
  }
  return out;
}

MissionMetrics Mission::metrics() const {
  const Impl& m = *impl_;
  MissionMetrics out;
  out.generated = static_cast<int>(m.events.size());
  std::vector<double> waits;
  for (const auto& e : m.events) {
    if (e.served) {
      ++out.served;
      waits.push_back(*e.waiting_time);
    } else if (e.done) {
      ++out.unserved;
    }
  }
  out.queued = static_cast<int>(m.handling.queued());
  if (!waits.empty()) {
    out.mean_waiting_time = std::accumulate(waits.begin(), waits.end(), 0.0) / static_cast<double>(waits.size());
    std::sort(waits.begin(), waits.end());
    // Nearest-rank percentile.
    const auto rank = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(waits.size())));
    out.p95_waiting_time = waits[std::clamp<std::size_t>(rank, 1, waits.size()) - 1];
  }
  out.min_separation = std::isfinite(m.min_separation) ? m.min_separation : 0.0;
  out.separation_violations = m.separation_violations;
  for (const auto& r : m.rec) out.distance_flown += r.distance_flown;
  out.real_time_factor = m.times.total > 0.0 ? m.now() / m.times.total : 0.0;
  return out;
}

RegionsView Mission::regions() const {
  const Impl& m = *impl_;
  if (m.regions_cached && m.regions_cache.version == m.regions_version) return m.regions_cache;
  RegionsView view;
  view.version = m.regions_version;
  const int full_levels = std::max(1, m.full_problem.levels());
  view.levels = full_levels;
  view.owner.assign(static_cast<std::size_t>(full_levels), std::vector<std::int32_t>(m.sc.grid.size(), -1));
  std::vector<int> free;
  std::vector<Vec3> targets;
  for (std::size_t i = 0; i < m.rec.size(); ++i)
    if (m.rec[i].status == VehicleStatus::free && m.rec[i].has_cover_target) {
      free.push_back(static_cast<int>(i));
      targets.push_back(m.rec[i].cover_target);
    }
  if (!free.empty()) {
    // On the scenario's grid: paper and static use the levels the free UAVs can serve, lloyd the sum.
    coverage::CoverageProblem problem = m.full_problem;
    problem.speeds.clear();
    if (problem.cost == CostKind::travel_time)
      for (int v : free) problem.speeds.push_back(m.sc.vehicles[static_cast<std::size_t>(v)].speed);
    if (m.options.policy == CoveragePolicy::lloyd && problem.levels() > 1) {
      std::vector<double> sum(problem.grid.size(), 0.0);
      for (const auto& level : problem.density)
        for (std::size_t j = 0; j < sum.size(); ++j) sum[j] += level[j];
      problem.density = {sum};
    }
    const int levels = std::min(problem.levels(), static_cast<int>(free.size()));
    problem = coverage::restrict_levels(problem, levels);
    const auto z = coverage::responsibility_regions(problem, targets);
    for (int lv = 0; lv < z.levels() && lv < full_levels; ++lv)
      for (std::size_t c = 0; c < z.owner[static_cast<std::size_t>(lv)].size(); ++c) {
        const int o = z.owner[static_cast<std::size_t>(lv)][c];
        view.owner[static_cast<std::size_t>(lv)][c] = o >= 0 ? free[static_cast<std::size_t>(o)] : -1;
      }
  }
  m.regions_cache = view;
  m.regions_cached = true;
  return view;
}

}  // namespace ef::sim
