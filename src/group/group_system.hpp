// The paper's Group System (Fig. 1): Coverage places the free UAVs, Event Handling sends the m closest
// free UAVs to each event, first come first served, and the freed UAVs re-cover the area. A value-typed
// block: vehicle states, arrival reports, events and failures in; goals and assignments out. It decides
// everything a ground station decides and nothing a vehicle does; it holds no vehicle and no clock.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/messages.hpp"
#include "core/scenario.hpp"

namespace ef::group {

// How the free UAVs are placed between events (cli.md, `run --policy`).
enum class CoveragePolicy {
  paper,   // multi-density coverage of the levels the free UAVs can serve
  lloyd,   // classical one-density coverage of the summed demand
  static_  // the first coverage positions, never recomputed
};
// "paper", "lloyd" or "static" (the names of cli.md); nothing for any other name.
std::optional<CoveragePolicy> policy_from_name(std::string_view name);

enum class VehicleStatus : std::uint8_t { free, assigned, serving, failed };
const char* to_string(VehicleStatus status);

struct GroupOptions {
  CoveragePolicy policy = CoveragePolicy::paper;
  // An event at the head of the queue that needs more UAVs than are free: true takes the free ones now
  // and holds them at their slots; false (default) takes none until enough are free at once.
  bool hold_partial = false;
  // How far apart coverage targets are kept (at least vehicle.separation, ERRATA note 8). The mission
  // keeps them the avoidance's pass range apart (see docs/mission.md).
  double target_spacing = 0.5;
  // How far every goal (slots, coverage targets) keeps from the walls: the domain's sides, blocked cells
  // and obstacle boxes (FreeSpace::clearance; the mission passes the avoidance's wall clearance). 0: goals
  // only lie in free cells.
  double wall_clearance = 0.0;
  // The distance kept between claimed slots of different events, from UAVs out of service, and between
  // slots placed one by one (DispatchConfig::slot_spacing; 0: vehicle.separation). The mission passes the
  // avoidance's safety distance, at which hovering UAVs rest without pushing each other away.
  double slot_spacing = 0.0;
  // The spacing of an event's ring (DispatchConfig::ring_spacing; 0: vehicle.separation).
  double ring_spacing = 0.0;
  // How far outside its slot, within vehicle.arrival_radius, a UAV on an event holds (dispatch/hover_point.hpp;
  // 0: on the slot). The mission passes 0.7 of the arrival radius.
  double hover_offset = 0.0;
  // Threads of the coverage kernel (the first coverage, the bound, re-coverage): the positions do not
  // depend on it (the kernel adds its tiles' sums in tile order, docs/coverage.md).
  int threads = 1;
};

// One event as the Group System keeps it.
struct EventRecord {
  Event event;
  std::vector<int> holders;  // vehicles currently on it
  std::vector<int> arrived;  // those of them that have arrived
  std::vector<int> ever;     // every vehicle that was ever sent to it, in order
  bool served = false;       // all m arrived
  bool done = false;         // service finished, or rejected
  bool rejected = false;
  std::string reason;        // why it was rejected
  std::optional<double> waiting_time;  // from its time to the arrival of its m-th UAV
  double served_at = 0.0;
  int stall_reports = 0;  // stalls of its UAVs while it was flown to (docs/liveness.md, the last rung)
};

// One vehicle as the Group System sees it.
struct VehicleRecord {
  VehicleStatus status = VehicleStatus::free;
  int event = -1;                      // the event it is on, or -1
  bool has_cover_target = false;
  Vec3 cover_target = Vec3::Zero();    // where it flies as a free UAV (separated), domain coordinates
};

// The responsibility regions Z^1..Z^M of the free UAVs at their current coverage targets:
// owner[m-1][cell] is the index of the m-th closest free UAV, or -1 (blocked cell, or level m above the
// number of free UAVs). `version` changes whenever they change.
struct ResponsibilityRegions {
  std::uint64_t version = 0;
  int levels = 0;
  std::vector<std::vector<std::int32_t>> owner;
};

// What one tick takes: the time, every vehicle's measured state (VehicleState::vehicle its index), and
// the arrival reports that came since the last tick (reports may also come one by one, report()).
struct GroupInput {
  double time = 0.0;
  std::vector<VehicleState> vehicles;
  std::vector<Arrival> arrivals;
};

// What the Group System sends: goals (in the order decided; a vehicle's last one counts) and the
// assignments made (which vehicles serve which event, on which slots).
struct GroupOutput {
  std::vector<Goal> goals;
  std::vector<Assignment> assignments;
};

// Wall-clock seconds spent per module (for the benchmarks; never part of a result).
struct GroupTimes {
  double coverage = 0.0;     // the initial coverage and re-coverage: descent, separation, target assignment
  double recoverage = 0.0;   // of `coverage`: the re-coverage batches alone
  int recoverage_calls = 0;  // descent batches run by re-coverage
  double dispatch = 0.0;     // Event Handling: travel fields, slot assignment
};

// UAVs on their way to a slot that stopped making progress (the liveness watch), and how many of them
// reached their slot after the Group System cleared their way.
struct StallCounts {
  int detected = 0;
  int resolved = 0;
  int respaced = 0;  // times an event's slots were placed again further apart (the second rung)
  int rejected = 0;  // events given up after kStallLimit stall reports of their UAVs
  int sequenced = 0;  // times an event's UAVs were sent in one at a time (entry in order, docs/liveness.md)
  int yielded = 0;    // times an event gave way to an older one whose slots crowd it (priority by age)
};

// How much further apart an event's slots are placed at each stall report after its first (m).
inline constexpr double kRespaceStep = 0.1;

// Stall reports (one per ProgressConfig::stall_time per stalled UAV) after which an event whose UAVs cannot
// reach their slots is rejected, its UAVs released: the last rung of the resolution (docs/liveness.md).
inline constexpr int kStallLimit = 4;

class GroupSystem {
 public:
  GroupSystem(const Scenario& scenario, const GroupOptions& options);
  ~GroupSystem();
  GroupSystem(const GroupSystem&) = delete;
  GroupSystem& operator=(const GroupSystem&) = delete;

  // The initial coverage (every UAV free): a coverage goal for each, from where the vehicles are.
  GroupOutput start(const std::vector<VehicleState>& vehicles);

  // Why an event would be rejected at once (outside the domain, in a blocked cell, uavs < 1 or above the
  // vehicles in service, no room for its slots), or nullopt.
  std::optional<std::string> check(const Event& event) const;
  // An event appears (its id is ignored): queued first come, first served, or rejected at once with the
  // reason. Returns the id it is known by from now on.
  int add_event(Event event);
  // A vehicle failed (or came back): its work is handed on. Returns false when nothing changed. The
  // vehicle itself lands (or takes off again): that is the vehicle's business, not the Group System's.
  bool set_failed(int vehicle, bool failed);
  // An Individual System's arrival report; one that does not match the vehicle's assignment is ignored.
  void report(const Arrival& arrival);
  // One tick of the Group System (10 Hz in the mission): arrivals, service ends, Event Handling, then
  // re-coverage of the free UAVs.
  GroupOutput tick(const GroupInput& input);
  // The end: every event neither served nor done yet is closed unserved, with this reason.
  void close_open_events(const std::string& reason);

  const std::vector<EventRecord>& events() const;
  const std::vector<VehicleRecord>& vehicles() const;
  std::size_t queued() const;
  int active_count() const;
  // True while re-coverage still has descent batches to run.
  bool recovering() const;
  ResponsibilityRegions regions() const;
  // Changes whenever the regions do (regions() recomputes them).
  std::uint64_t regions_version() const;
  // The coverage bound: J_exp with travel-time cost f_i(x) = x / max_speed for the whole fleet at its
  // optimal positions, divided by the total event rate: the expected waiting time of an ideal free fleet.
  double coverage_bound() const;
  GroupTimes times() const;
  StallCounts stalls() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ef::group
