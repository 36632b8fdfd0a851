// The Group System; see group_system.hpp. Coverage (the initial optimisation and the warm-started
// re-coverage batches, target separation and assignment) and Event Handling (the queue and the slots,
// in dispatch/) meet here, with the event and vehicle state machine that ties them together.
#include <fmt/format.h>

#include "group/group_system.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>

#include "core/frame.hpp"
#include "group/coverage/coarsen.hpp"
#include "group/coverage/coverage_cost.hpp"
#include "group/coverage/coverage_problem.hpp"
#include "group/coverage/optimiser.hpp"
#include "group/dispatch/assignment.hpp"
#include "group/dispatch/entry_order.hpp"
#include "group/dispatch/priority_by_age.hpp"
#include "group/dispatch/event_handling.hpp"
#include "group/dispatch/hover_point.hpp"
#include "group/dispatch/progress_monitor.hpp"
#include "group/dispatch/slots.hpp"
#include "individual/planning/travel_field.hpp"

namespace ef::group {

std::optional<CoveragePolicy> policy_from_name(std::string_view name) {
  if (name == "paper") return CoveragePolicy::paper;
  if (name == "lloyd") return CoveragePolicy::lloyd;
  if (name == "static") return CoveragePolicy::static_;
  return std::nullopt;
}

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

constexpr int kDescentBatch = 4;  // coverage iterations per tick, so re-coverage never stalls the clock
constexpr int kMaxBatches = 4;    // then the targets are final until the free set changes again

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Policy lloyd's one density: every level's phi summed per cell (the problem unchanged with one level).
coverage::CoverageProblem summed_demand(coverage::CoverageProblem problem) {
  if (problem.levels() <= 1) return problem;
  std::vector<double> sum(problem.grid.size(), 0.0);
  for (const auto& level : problem.density)
    for (std::size_t j = 0; j < sum.size(); ++j) sum[j] += level[j];
  problem.density = {sum};
  return problem;
}

// What the Group System keeps of each vehicle beyond its public record.
struct CoverageState {
  bool has_raw_target = false;
  Vec3 raw_target = Vec3::Zero();      // the optimiser's position (warm start), domain coordinates
  Vec3 initial_target = Vec3::Zero();  // the first coverage position (policy static)
  std::optional<Goal> sent;            // the last goal sent
};

}  // namespace

struct GroupSystem::Impl {
  Scenario sc;
  GroupOptions options;
  FreeSpace space;  // where goals may lie: the free part of the domain, a wall clearance in
  dispatch::EventHandling handling;
  std::vector<EventRecord> events;
  std::vector<VehicleRecord> rec;
  std::vector<CoverageState> cov;
  std::vector<Vec3> positions;  // the vehicles' last measured positions (flight coordinates)
  GroupOutput out;              // what the call in progress sends
  double now = 0.0;             // the time of the call in progress

  // Liveness: assigned UAVs that make no progress towards their slot (progress_monitor.hpp).
  dispatch::ProgressMonitor progress;
  std::vector<std::uint8_t> stalled;  // per vehicle: stalled since its goal was sent
  std::vector<int> arrived_now;       // vehicles whose arrival this tick reported
  StallCounts stalls;
  // Entry in order (entry_order.hpp; docs/liveness.md): per vehicle, whether it holds back for its turn,
  // and once its turn has come, the waypoints still to fly round the parked slots (domain coordinates).
  struct Entering {
    bool waiting = false;
    std::vector<Vec3> route;
    std::size_t leg = 0;
  };
  std::vector<Entering> entering;
  struct EntrySequence {
    std::vector<int> order;   // slot indices
    std::size_t next = 0;     // order[next] is the slot whose UAV flies in now
    std::vector<int> holder;  // per slot
    std::optional<dispatch::EntryMap> map;
  };
  std::map<int, EntrySequence> sequences;  // by event id

  coverage::CoverageProblem full_problem;    // every level, the scenario's cost
  coverage::CoverageProblem coarse_problem;  // the same on the re-coverage grid (see coarsen)
  coverage::CoverageProblem lloyd_problem;   // one level: the summed demand (re-coverage grid)
  std::vector<std::optional<coverage::CoverageProblem>> level_problems;  // paper: levels <= L
  bool free_changed = true;
  bool descent_active = false;
  int descent_batches = 0;
  std::vector<int> descent_vehicles;
  std::vector<Vec3> descent_positions;
  std::uint64_t regions_version = 0;
  double bound = 0.0;
  GroupTimes times;

  Impl(const Scenario& scenario, const GroupOptions& opts)
      : sc(scenario),
        options(opts),
        space(sc.grid, sc.domain.obstacles, opts.wall_clearance),
        handling(sc.grid,
                 dispatch::DispatchConfig{sc.vehicle.separation, sc.vehicle.max_speed,
                                          opts.hold_partial ? dispatch::QueuePolicy::hold : dispatch::QueuePolicy::wait,
                                          opts.slot_spacing, opts.ring_spacing},
                 space),
        progress(sc.vehicles.size()) {
    rec.resize(sc.vehicles.size());
    stalled.assign(sc.vehicles.size(), 0);
    entering.resize(sc.vehicles.size());
    cov.resize(sc.vehicles.size());
    positions.assign(sc.vehicles.size(), Vec3::Zero());
    full_problem = coverage::make_coverage_problem(sc);
    coarse_problem = coverage::coarsen(full_problem, coverage::kRecoverageCells);
    lloyd_problem = summed_demand(coarse_problem);
    level_problems.resize(static_cast<std::size_t>(full_problem.levels()) + 1);
  }

  int active_count() const {
    int k = 0;
    for (const auto& r : rec) k += r.status != VehicleStatus::failed ? 1 : 0;
    return k;
  }

  void take_positions(const std::vector<VehicleState>& vehicles) {
    for (std::size_t k = 0; k < vehicles.size(); ++k) {
      const int v = vehicles[k].vehicle >= 0 ? vehicles[k].vehicle : static_cast<int>(k);
      if (v < static_cast<int>(positions.size())) positions[static_cast<std::size_t>(v)] = vehicles[k].position;
    }
  }
  Vec3 domain_position(int v) const { return to_domain(sc, positions[static_cast<std::size_t>(v)]); }

  // ---- Coverage ----------------------------------------------------------------------------------

  // The problem the free UAVs solve: paper = the levels they can serve (ERRATA note 9), lloyd = one
  // density of the summed demand, both with the free UAVs' speeds for travel_time.
  coverage::CoverageProblem problem_for(const std::vector<int>& free, CoveragePolicy policy) {
    coverage::CoverageProblem p;
    if (policy == CoveragePolicy::lloyd) {
      p = lloyd_problem;
    } else {
      const int levels = std::clamp(static_cast<int>(free.size()), 1, std::max(1, full_problem.levels()));
      auto& cached = level_problems[static_cast<std::size_t>(levels)];
      if (!cached) cached = coverage::restrict_levels(coarse_problem, levels);
      p = *cached;
    }
    p.speeds.clear();
    if (p.cost == CostKind::travel_time)
      for (int v : free) p.speeds.push_back(sc.vehicles[static_cast<std::size_t>(v)].speed);
    return p;
  }
  coverage::CoverageProblem problem_for(const std::vector<int>& free) { return problem_for(free, options.policy); }

  void initial_coverage() {
    const auto t0 = Clock::now();
    std::vector<int> all(rec.size());
    std::iota(all.begin(), all.end(), 0);
    std::vector<Vec3> starts;
    for (const auto& v : sc.vehicles) starts.push_back(to_domain(sc, v.start));
    coverage::OptimiserOptions opt;
    opt.threads = options.threads;
    opt.max_iterations = rec.size() <= 20 ? 300 : 100;
    opt.starts = rec.size() <= 12 ? 4 : 1;
    opt.seed = sc.seed;
    opt.tolerance = 1e-7;
    // The first coverage positions of the paper's multi-density problem (policy static keeps them).
    const auto paper = coverage::optimise_coverage(problem_for(all, CoveragePolicy::paper), starts, opt);
    for (std::size_t i = 0; i < rec.size(); ++i) cov[i].initial_target = paper.positions[i];
    // The coverage bound: travel-time cost at the optimum, per unit of event rate.
    // Descended on the re-coverage grid, then evaluated on the scenario's grid.
    coverage::CoverageProblem travel = coarse_problem;
    travel.cost = CostKind::travel_time;
    travel.speeds.assign(rec.size(), sc.vehicle.max_speed);
    coverage::OptimiserOptions tight = opt;
    tight.starts = 1;
    tight.max_iterations = 30;
    const auto best = coverage::descend_coverage(travel, paper.positions, tight);
    coverage::CoverageProblem travel_fine = full_problem;
    travel_fine.cost = CostKind::travel_time;
    travel_fine.speeds.assign(rec.size(), sc.vehicle.max_speed);
    const double mass = travel_fine.total_mass();
    bound = mass > 0.0 ? coverage::coverage_cost(travel_fine, best.positions) / mass : 0.0;
    times.coverage += seconds_since(t0);
    if (options.policy == CoveragePolicy::lloyd) {
      const auto lloyd = coverage::optimise_coverage(problem_for(all), starts, opt);
      apply_targets(all, lloyd.positions);
    } else {
      apply_targets(all, paper.positions);
    }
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
      return;
    }
    if (options.policy == CoveragePolicy::static_) {
      std::vector<Vec3> targets;
      for (int v : free) targets.push_back(cov[static_cast<std::size_t>(v)].initial_target);
      apply_targets(free, targets, /*reassign=*/false);
      return;
    }
    // Warm start: every UAV that was free keeps its last optimiser position; a newly freed one starts
    // where it is.
    descent_vehicles = free;
    descent_positions.clear();
    for (int v : free) {
      const auto& c = cov[static_cast<std::size_t>(v)];
      descent_positions.push_back(c.has_raw_target ? c.raw_target : domain_position(v));
    }
    descent_batches = 0;
    descent_active = true;
    continue_recoverage();
  }

  void continue_recoverage() {
    const auto t0 = Clock::now();
    const auto problem = problem_for(descent_vehicles);
    coverage::OptimiserOptions opt;
    opt.threads = options.threads;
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

  // Separates the targets (ERRATA note 8), assigns them to the free UAVs so that the longest flight is
  // as short as possible, and sends the goals that changed.
  void apply_targets(const std::vector<int>& free, const std::vector<Vec3>& raw, bool reassign = true) {
    const auto t0 = Clock::now();
    std::vector<Vec3> fixed;
    for (std::size_t i = 0; i < rec.size(); ++i)
      if (rec[i].status == VehicleStatus::assigned || rec[i].status == VehicleStatus::serving)
        fixed.push_back(to_domain(sc, cov[i].sent->position));
    // A stalled UAV's way to its slot is kept clear of coverage targets: the free UAVs step aside. So are
    // the places where UAVs hold back for their turn, and the routes of those flying in.
    auto corridor = [&](const Vec3& from, const Vec3& to) {
      const int samples = 1 + static_cast<int>(std::ceil((to - from).norm() / (0.5 * options.target_spacing)));
      for (int k = 0; k <= samples; ++k) fixed.push_back(from + (to - from) * (static_cast<double>(k) / samples));
    };
    for (std::size_t i = 0; i < rec.size(); ++i) {
      if (rec[i].status != VehicleStatus::assigned) continue;
      const Entering& en = entering[i];
      if (en.waiting && cov[i].sent->hover) fixed.push_back(to_domain(sc, *cov[i].sent->hover));
      Vec3 from = domain_position(static_cast<int>(i));
      for (std::size_t k = en.leg; k < en.route.size(); ++k) {
        corridor(from, en.route[k]);
        from = en.route[k];
      }
      if (stalled[i] && en.route.empty() && !en.waiting) corridor(from, to_domain(sc, cov[i].sent->position));
    }
    const auto targets = dispatch::resolve_separation(raw, fixed, options.target_spacing, sc.grid, 200, &space);
    std::vector<int> target_of(free.size());
    std::iota(target_of.begin(), target_of.end(), 0);
    bool uniform_speed = true;
    for (const auto& v : sc.vehicles) uniform_speed = uniform_speed && v.speed == sc.vehicles[0].speed;
    if (reassign && (sc.cost == CostKind::squared || uniform_speed) && free.size() > 1) {
      const bool open = sc.grid.free_count() == sc.grid.size();
      std::vector<std::vector<double>> cost(free.size(), std::vector<double>(targets.size()));
      if (open) {
        for (std::size_t r = 0; r < free.size(); ++r) {
          const Vec3 here = domain_position(free[r]);
          for (std::size_t c = 0; c < targets.size(); ++c) cost[r][c] = (targets[c] - here).norm();
        }
      } else {
        planning::TravelField field(sc.grid);
        std::vector<std::size_t> cells;
        for (int v : free) cells.push_back(field.nearest_free_cell(domain_position(v)));
        for (std::size_t c = 0; c < targets.size(); ++c) {
          const auto& d = field.compute(targets[c]);
          for (std::size_t r = 0; r < free.size(); ++r) cost[r][c] = d[cells[r]];
        }
      }
      const auto result = dispatch::bottleneck_assignment(cost);
      if (result.feasible)
        for (std::size_t c = 0; c < targets.size(); ++c)
          target_of[static_cast<std::size_t>(result.row_of[c])] = static_cast<int>(c);
    }
    times.coverage += seconds_since(t0);
    for (std::size_t r = 0; r < free.size(); ++r) {
      const std::size_t v = static_cast<std::size_t>(free[r]);
      const std::size_t c = static_cast<std::size_t>(target_of[r]);
      auto& u = rec[v];
      const bool moved =
          !u.has_cover_target || (targets[c] - u.cover_target).norm() > 0.5 * sc.vehicle.arrival_radius;
      cov[v].raw_target = raw[c];
      cov[v].has_raw_target = true;
      u.cover_target = targets[c];
      u.has_cover_target = true;
      const bool goal_differs = !cov[v].sent || cov[v].sent->kind != Goal::Kind::coverage;
      if (moved || goal_differs)
        send_goal(Goal{static_cast<int>(v), to_flight(sc, targets[c]), Goal::Kind::coverage, -1, std::nullopt});
    }
    // After reassignment the warm start follows the vehicle that now owns each position.
    if (descent_active || !descent_vehicles.empty()) {
      descent_vehicles = free;
      descent_positions.assign(free.size(), Vec3::Zero());
      for (std::size_t r = 0; r < free.size(); ++r)
        descent_positions[r] = cov[static_cast<std::size_t>(free[r])].raw_target;
    }
    ++regions_version;
  }

  // The goal of a UAV sent to `slot` of `event`: the slot, and where it holds there (hover_point.hpp).
  Goal event_goal(int vehicle, const Event& event, const Vec3& slot, const std::vector<Vec3>& claims) const {
    Goal g{vehicle, to_flight(sc, slot), Goal::Kind::event, event.id, std::nullopt};
    if (options.hover_offset > 0.0 && event.uavs > 1) {
      const auto slots = handling.slots(event.id);
      const double reach = (slots.empty() ? 0.0 : (slots[0] - event.position).head<2>().norm()) +
                           2.0 * sc.vehicle.separation + options.hover_offset;
      if (!dispatch::holds_outside(event.position, slots, claims, reach) || crowded_by_uavs(event, reach)) return g;
      const double keep = handling.config().spacing() + options.hover_offset;
      const double wall_room = space.clearance() + sc.vehicle.separation;
      const Vec3 h = dispatch::hover_point(space, event.position, slot, claims, options.hover_offset, keep, wall_room);
      if (h != slot) g.hover = to_flight(sc, h);
    }
    return g;
  }

  // True when a UAV not on `event` is within `reach` of it (a dense fleet: its UAVs hold on their slots).
  bool crowded_by_uavs(const Event& event, double reach) const {
    for (std::size_t u = 0; u < rec.size(); ++u)
      if (rec[u].event != event.id && (domain_position(static_cast<int>(u)) - event.position).head<2>().norm() < reach)
        return true;
    return false;
  }

  // UAV v, on an event, is sent its slot again where the rule now puts its held point elsewhere (the same
  // slot: its progress watch goes on).
  void hold_again(std::size_t v, const std::vector<Vec3>& claims) {
    if (entering[v].waiting || !entering[v].route.empty()) return;  // entry in order sends its own goals
    const auto& sent = cov[v].sent;
    const Goal g = event_goal(static_cast<int>(v), events[static_cast<std::size_t>(sent->event)].event,
                              to_domain(sc, sent->position), claims);
    if (g.hover == sent->hover) return;
    cov[v].sent = g;
    out.goals.push_back(g);
  }

  // Held points after this tick's arrivals and assignments (hover_point.hpp). A UAV that arrived at the slot
  // of an event still short of its m while sent to hold on it (the event not on its own then, or a slot
  // placed again) holds outside from now on where the rule lets it; new claims may lie where UAVs already
  // hold outside their slots, and those whose held point the rule now moves are sent it.
  void update_held_points(const std::vector<Vec3>& claims, bool new_claims) {
    for (const int v : arrived_now) {
      const auto vi = static_cast<std::size_t>(v);
      const auto& sent = cov[vi].sent;
      if (!sent || sent->kind != Goal::Kind::event || rec[vi].status != VehicleStatus::serving) continue;
      const EventRecord& e = events[static_cast<std::size_t>(sent->event)];
      if (!e.served && !e.done) hold_again(vi, claims);
    }
    if (!new_claims) return;
    for (std::size_t v = 0; v < rec.size(); ++v) {
      const auto& sent = cov[v].sent;
      if (!sent || !sent->hover || sent->kind != Goal::Kind::event) continue;
      if (rec[v].status == VehicleStatus::assigned || rec[v].status == VehicleStatus::serving) hold_again(v, claims);
    }
  }

  void send_goal(const Goal& goal) {
    cov[static_cast<std::size_t>(goal.vehicle)].sent = goal;
    progress.reset(static_cast<std::size_t>(goal.vehicle), now);
    out.goals.push_back(goal);
  }

  // ---- Event Handling and the state machine ------------------------------------------------------

  int add_event(Event event) {
    EventRecord r;
    event.id = static_cast<int>(events.size());
    r.event = event;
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
    stalled[v] = 0;
    entering[v] = {};
    rec[v].status = VehicleStatus::free;
    rec[v].event = -1;
    cov[v].has_raw_target = false;  // it starts its coverage descent where it is
    rec[v].has_cover_target = false;
    free_changed = true;
  }

  // ---- Entry in order (entry_order.hpp; docs/liveness.md) --------------------------------------------

  // The event's UAVs go in one at a time, in an order in which every slot can be reached past those
  // already parked; the others hold back outside until their turn. Nothing changes where no such order
  // exists (or the event is partly held, has more than kMaxEntrySlots slots, or the domain is 3-D).
  void start_entry(EventRecord& e, const dispatch::FleetStatus& fleet) {
    drop_entry(e);
    const auto slots = handling.slots(e.event.id);
    const auto holder = handling.holders(e.event.id);
    const auto m = slots.size();
    if (space.dims() == 3 || m < 2 || m > static_cast<std::size_t>(dispatch::kMaxEntrySlots) ||
        holder.size() != m || std::find(holder.begin(), holder.end(), -1) != holder.end())
      return;
    const double spacing = handling.config().spacing();
    dispatch::EntryConfig config;
    config.safety = spacing;
    config.reach = sc.vehicle.arrival_radius;
    config.spacing = spacing;
    std::uint32_t parked = 0;
    for (std::size_t k = 0; k < m; ++k)
      if (std::find(e.arrived.begin(), e.arrived.end(), holder[k]) != e.arrived.end()) parked |= 1u << k;
    const std::vector<Vec3> claims = handling.claimed_slots(fleet);
    std::vector<Vec3> others = claims;
    for (const Vec3& sl : slots)
      if (auto it = std::find(others.begin(), others.end(), sl); it != others.end()) others.erase(it);
    EntrySequence seq;
    seq.map.emplace(space, e.event.position, slots, 3.5 * spacing, config, others);
    const auto plan = dispatch::plan_entry(*seq.map, parked);
    if (!plan || plan->kept >= m) return;
    seq.order = plan->order;
    seq.next = plan->kept;
    seq.holder = holder;
    // The UAVs after the first to go in hold back, two slot spacings and more beyond the farthest slot,
    // clear of every claim.
    double extent = 0.0;
    for (const Vec3& sl : slots) extent = std::max(extent, (sl - e.event.position).head<2>().norm());
    std::vector<Vec3> from;
    std::vector<int> waiting;
    for (std::size_t i = seq.next + 1; i < m; ++i) {
      const int v = holder[static_cast<std::size_t>(seq.order[i])];
      waiting.push_back(v);
      from.push_back(domain_position(v));
    }
    std::vector<Vec3> keep_clear = claims;
    for (std::size_t u = 0; u < rec.size(); ++u)
      if (rec[u].event != e.event.id && rec[u].status != VehicleStatus::failed) keep_clear.push_back(domain_position(static_cast<int>(u)));
    const auto holds = dispatch::hold_back_points(space, e.event.position, extent + 2.0 * spacing, from, keep_clear, spacing);
    for (std::size_t i = 0; i < waiting.size(); ++i) {
      const auto v = static_cast<std::size_t>(waiting[i]);
      const std::size_t k = static_cast<std::size_t>(seq.order[seq.next + 1 + i]);
      std::erase(e.arrived, waiting[i]);
      rec[v].status = VehicleStatus::assigned;
      entering[v] = {};
      entering[v].waiting = true;
      stalled[v] = 0;
      send_goal(Goal{waiting[i], to_flight(sc, slots[k]), Goal::Kind::event, e.event.id, to_flight(sc, holds[i])});
    }
    sequences[e.event.id] = std::move(seq);
    ++stalls.sequenced;
    fly_in_next(e.event.id);
  }

  // ---- Priority by age (priority_by_age.hpp; docs/liveness.md) ----------------------------------------

  dispatch::EventClaims claims_of(const EventRecord& e) const {
    return dispatch::EventClaims{e.event.id, e.event.time, e.event.position, handling.slots(e.event.id)};
  }

  // Event w gives way to the older event `until`: its claims and UAVs are released, and it waits in the
  // queue, keeping its place, until `until` is over; then it is placed and flown to afresh.
  void withdraw(EventRecord& w, int until) {
    sequences.erase(w.event.id);
    for (const int v : w.holders) release(static_cast<std::size_t>(v));
    w.holders.clear();
    w.arrived.clear();
    w.stall_reports = 0;
    handling.withdraw(w.event.id, until);
    ++stalls.yielded;
  }

  // At a stall report of e (from its second): of e and the unserved events whose slots crowd it, the
  // younger give way to the older. Returns whether e itself gave way (to the oldest of them).
  bool give_way(EventRecord& e) {
    std::vector<dispatch::EventClaims> open;
    for (const auto& n : events)
      if (n.event.id != e.event.id && !n.done && !n.served && !n.holders.empty()) open.push_back(claims_of(n));
    const auto rule = dispatch::give_way(claims_of(e), open, handling.config().spacing());
    if (rule.self_to >= 0) {
      withdraw(e, rule.self_to);
      return true;
    }
    for (const int n : rule.others) withdraw(events[static_cast<std::size_t>(n)], e.event.id);
    return false;
  }

  // The UAV whose turn has come flies in, round the slots already parked.
  void fly_in_next(int event) {
    auto it = sequences.find(event);
    if (it == sequences.end()) return;
    EntrySequence& seq = it->second;
    if (seq.next >= seq.order.size()) return;
    std::uint32_t parked = 0;
    for (std::size_t i = 0; i < seq.next; ++i) parked |= 1u << seq.order[i];
    const int j = seq.order[seq.next];
    const auto v = static_cast<std::size_t>(seq.holder[static_cast<std::size_t>(j)]);
    EventRecord& e = events[static_cast<std::size_t>(event)];
    std::erase(e.arrived, static_cast<int>(v));
    rec[v].status = VehicleStatus::assigned;
    entering[v] = {};
    entering[v].route = seq.map->route(domain_position(static_cast<int>(v)), j, parked);
    send_route_goal(v);
  }

  void send_route_goal(std::size_t v) {
    const Entering& en = entering[v];
    Goal g{static_cast<int>(v), to_flight(sc, en.route.back()), Goal::Kind::event, rec[v].event, std::nullopt};
    if (en.leg + 1 < en.route.size()) g.hover = to_flight(sc, en.route[en.leg]);  // the next waypoint first
    send_goal(g);
  }

  // A UAV flying in moves on to its next waypoint once within a slot spacing's fifth of the one it flies to.
  void step_routes() {
    const double near = 0.2 * handling.config().spacing();
    for (std::size_t v = 0; v < entering.size(); ++v) {
      Entering& en = entering[v];
      if (en.leg + 1 >= en.route.size()) continue;
      if ((domain_position(static_cast<int>(v)) - en.route[en.leg]).head<2>().norm() > near) continue;
      ++en.leg;
      send_route_goal(v);
    }
  }

  // Entry in order ends for the event: its UAVs still holding back fly to their slots.
  void drop_entry(EventRecord& e) {
    auto it = sequences.find(e.event.id);
    if (it == sequences.end()) return;
    sequences.erase(it);
    for (const int h : e.holders) {
      const auto v = static_cast<std::size_t>(h);
      const bool was = entering[v].waiting || !entering[v].route.empty();
      entering[v] = {};
      if (was && cov[v].sent && !e.done && !e.served) {
        Goal g = *cov[v].sent;
        g.hover.reset();
        send_goal(g);
      }
    }
  }

  bool set_failed(std::size_t v, bool failed) {
    auto& r = rec[v];
    if (failed) {
      if (r.status == VehicleStatus::failed) return false;
      if (r.event >= 0) {
        entering[v] = {};  // it lands: no goal for it
        drop_entry(events[static_cast<std::size_t>(r.event)]);
        EventRecord& e = events[static_cast<std::size_t>(r.event)];
        std::erase(e.holders, static_cast<int>(v));
        std::erase(e.arrived, static_cast<int>(v));
        if (!e.served && !e.done) handling.reopen(e.event.id, static_cast<int>(v));
      }
      r.status = VehicleStatus::failed;
      stalled[v] = 0;
      r.event = -1;
      cov[v].has_raw_target = r.has_cover_target = false;
    } else {
      if (r.status != VehicleStatus::failed) return false;
      r.status = VehicleStatus::free;
    }
    free_changed = true;
    return true;
  }

  void report(const Arrival& a) {
    if (a.vehicle < 0 || a.vehicle >= static_cast<int>(rec.size())) return;
    auto& r = rec[static_cast<std::size_t>(a.vehicle)];
    if (r.status != VehicleStatus::assigned || r.event != a.event) return;
    if (entering[static_cast<std::size_t>(a.vehicle)].waiting) return;  // passing its slot on its way out
    r.status = VehicleStatus::serving;
    entering[static_cast<std::size_t>(a.vehicle)] = {};
    if (stalled[static_cast<std::size_t>(a.vehicle)]) {
      stalled[static_cast<std::size_t>(a.vehicle)] = 0;
      ++stalls.resolved;
    }
    EventRecord& e = events[static_cast<std::size_t>(r.event)];
    e.arrived.push_back(a.vehicle);
    arrived_now.push_back(a.vehicle);
    if (!e.served && static_cast<int>(e.arrived.size()) >= e.event.uavs) {
      e.served = true;
      e.served_at = a.time;
      e.waiting_time = a.time - e.event.time;
    }
    if (auto it = sequences.find(e.event.id); it != sequences.end()) {
      EntrySequence& seq = it->second;
      if (e.served) {
        sequences.erase(it);
      } else if (seq.next < seq.order.size() &&
                 seq.holder[static_cast<std::size_t>(seq.order[seq.next])] == a.vehicle) {
        ++seq.next;
        fly_in_next(e.event.id);
      }
    }
  }

  void tick(const GroupInput& in) {
    now = in.time;
    take_positions(in.vehicles);
    for (const Arrival& a : in.arrivals) report(a);
    const double t = in.time;
    for (auto& e : events) {
      if (!e.served || e.done || t < e.served_at + sc.service_time) continue;
      e.done = true;
      handling.complete(e.event.id);
      for (int v : e.holders) release(static_cast<std::size_t>(v));
    }
    // Event Handling.
    const auto t0 = Clock::now();
    dispatch::FleetStatus fleet;
    for (std::size_t i = 0; i < rec.size(); ++i) {
      fleet.positions.push_back(domain_position(static_cast<int>(i)));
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
    const bool holding = options.hover_offset > 0.0 && (!outcome.assignments.empty() || !arrived_now.empty());
    const std::vector<Vec3> claims = holding ? handling.claimed_slots(fleet) : std::vector<Vec3>{};
    for (const Assignment& a : outcome.assignments) {
      EventRecord& e = events[static_cast<std::size_t>(a.event)];
      for (std::size_t k = 0; k < a.vehicles.size(); ++k) {
        const std::size_t v = static_cast<std::size_t>(a.vehicles[k]);
        rec[v].status = VehicleStatus::assigned;
        rec[v].event = a.event;
        e.holders.push_back(a.vehicles[k]);
        e.ever.push_back(a.vehicles[k]);
      }
      for (std::size_t k = 0; k < a.vehicles.size(); ++k) {
        send_goal(event_goal(a.vehicles[k], e.event, a.slots[k], claims));
      }
      out.assignments.push_back(a);
      free_changed = true;
    }
    if (holding) update_held_points(claims, !outcome.assignments.empty());
    arrived_now.clear();
    step_routes();
    // Progress: an assigned UAV that has come no closer to its slot for a while is stalled; the free UAVs
    // are then re-placed clear of its way (apply_targets).
    for (std::size_t i = 0; i < rec.size(); ++i) {
      if (rec[i].status != VehicleStatus::assigned || !cov[i].sent || entering[i].waiting) continue;
      if (!progress.observe(i, t, (positions[i] - cov[i].sent->position).norm())) continue;
      if (!stalled[i]) ++stalls.detected;
      stalled[i] = 1;
      free_changed = true;
      if (cov[i].sent->hover) {
        // The first rung for a UAV that holds outside its slot: it is sent the slot itself (the same goal,
        // within the arrival radius of where it is held back from).
        Goal g = *cov[i].sent;
        g.hover.reset();
        cov[i].sent = g;
        out.goals.push_back(g);
      }
      EventRecord& e = events[static_cast<std::size_t>(rec[i].event)];
      ++e.stall_reports;
      if (e.served || e.done) continue;
      // Priority by age: where the unserved events whose slots crowd each other stall, the younger give way.
      if (e.stall_reports >= 2 && give_way(e)) continue;
      if (e.stall_reports < kStallLimit) {
        // The second rung, from the second report on: the event's slots placed again, kRespaceStep further
        // apart each time, so that UAVs pressed together (against a wall, say) get room; its UAVs, those
        // already there included, fly to their new slots.
        if (e.stall_reports >= 2) {
          const auto moved = handling.respace(e.event.id, kRespaceStep * (e.stall_reports - 1), fleet);
          for (const auto& [v, slot] : moved) {
            auto& r = rec[static_cast<std::size_t>(v)];
            if (r.status == VehicleStatus::serving) r.status = VehicleStatus::assigned;
            std::erase(e.arrived, v);
            send_goal(Goal{v, to_flight(sc, slot), Goal::Kind::event, e.event.id, std::nullopt});
          }
          if (!moved.empty()) ++stalls.respaced;
          start_entry(e, fleet);
        }
        continue;
      }
      // The last rung: the event's UAVs have been held from their slots through kStallLimit reports, after
      // the free UAVs cleared their way at each. It is rejected, its claims and UAVs released, so that no
      // event waits on a geometry that does not resolve.
      e.rejected = true;
      e.done = true;
      e.reason = fmt::format("its UAVs could not reach their slots ({} stalls of {} s)", kStallLimit,
                             progress.config().stall_time);
      drop_entry(e);
      handling.complete(e.event.id);
      for (int v : e.holders) release(static_cast<std::size_t>(v));
      e.holders.clear();
      ++stalls.rejected;
    }
    if (free_changed)
      start_recoverage();
    else if (descent_active)
      continue_recoverage();
  }

  GroupOutput take_output() {
    GroupOutput o = std::move(out);
    out = {};
    return o;
  }
};

GroupSystem::GroupSystem(const Scenario& scenario, const GroupOptions& options)
    : impl_(std::make_unique<Impl>(scenario, options)) {}
GroupSystem::~GroupSystem() = default;

GroupOutput GroupSystem::start(const std::vector<VehicleState>& vehicles) {
  impl_->take_positions(vehicles);
  impl_->initial_coverage();
  return impl_->take_output();
}

std::optional<std::string> GroupSystem::check(const Event& event) const {
  return impl_->handling.check(event, impl_->active_count());
}
int GroupSystem::add_event(Event event) { return impl_->add_event(std::move(event)); }
bool GroupSystem::set_failed(int vehicle, bool failed) {
  if (vehicle < 0 || vehicle >= static_cast<int>(impl_->rec.size())) return false;
  return impl_->set_failed(static_cast<std::size_t>(vehicle), failed);
}
void GroupSystem::report(const Arrival& arrival) { impl_->report(arrival); }
GroupOutput GroupSystem::tick(const GroupInput& input) {
  impl_->tick(input);
  return impl_->take_output();
}

void GroupSystem::close_open_events(const std::string& reason) {
  for (auto& e : impl_->events) {
    if (e.done || e.served) continue;
    e.done = true;
    e.reason = reason;
  }
}

const std::vector<EventRecord>& GroupSystem::events() const { return impl_->events; }
const std::vector<VehicleRecord>& GroupSystem::vehicles() const { return impl_->rec; }
std::size_t GroupSystem::queued() const { return impl_->handling.queued(); }
int GroupSystem::active_count() const { return impl_->active_count(); }
std::uint64_t GroupSystem::regions_version() const { return impl_->regions_version; }
bool GroupSystem::recovering() const { return impl_->descent_active; }
double GroupSystem::coverage_bound() const { return impl_->bound; }
GroupTimes GroupSystem::times() const { return impl_->times; }
StallCounts GroupSystem::stalls() const { return impl_->stalls; }

ResponsibilityRegions GroupSystem::regions() const {
  const Impl& m = *impl_;
  ResponsibilityRegions view;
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
  if (free.empty()) return view;
  // On the scenario's grid: paper and static use the levels the free UAVs can serve, lloyd the sum.
  coverage::CoverageProblem problem = m.full_problem;
  problem.speeds.clear();
  if (problem.cost == CostKind::travel_time)
    for (int v : free) problem.speeds.push_back(m.sc.vehicles[static_cast<std::size_t>(v)].speed);
  if (m.options.policy == CoveragePolicy::lloyd) problem = summed_demand(std::move(problem));
  // coverage::restrict_levels, in place (a copy of the densities is 24 MB at 1000 x 1000 cells).
  const int levels = std::clamp(static_cast<int>(free.size()), 1, std::max(1, problem.levels()));
  if (problem.levels() > levels) problem.density.resize(static_cast<std::size_t>(levels));
  const auto z = coverage::responsibility_regions(problem, targets);
  for (int lv = 0; lv < z.levels() && lv < full_levels; ++lv)
    for (std::size_t c = 0; c < z.owner[static_cast<std::size_t>(lv)].size(); ++c) {
      const int o = z.owner[static_cast<std::size_t>(lv)][c];
      view.owner[static_cast<std::size_t>(lv)][c] = o >= 0 ? free[static_cast<std::size_t>(o)] : -1;
    }
  return view;
}

}  // namespace ef::group
