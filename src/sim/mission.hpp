// The mission simulation (the paper's whole architecture, Fig. 1): events arrive, the Group System's
// Event Handling dispatches the m closest free UAVs on planned paths, the free UAVs re-cover the area,
// and every UAV flies its Individual System over full quadcopter dynamics. One clock drives it all.
//
// This header is the contract between the simulation and its users: `eventfleet run` (batch) and
// `eventfleet serve` (the live ground station). The server calls it from one thread under its own mutex.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/scenario.hpp"
#include "core/vec.hpp"
#include "group/group_system.hpp"
#include "sim/fleet_link.hpp"
#include "sim/flight_log.hpp"
#include "sim/metrics.hpp"
#include "sim/wait_breakdown.hpp"

namespace ef::sim {

// The policy and the vehicle states are the Group System's (src/group/group_system.hpp).
using group::CoveragePolicy;
using group::VehicleStatus;
using group::to_string;

struct VehicleView {
  std::string id;
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  VehicleStatus status = VehicleStatus::free;
  int event = -1;                 // the event being served, or -1
  std::vector<Vec3> path;         // the waypoints still to fly (may be empty)
  Vec3 goal = Vec3::Zero();
  double distance_flown = 0.0;    // m
};

struct EventView {
  int id = -1;
  double time = 0.0;              // when it appeared
  Vec3 position = Vec3::Zero();
  int uavs = 1;
  std::vector<std::string> vehicles;  // the vehicles assigned to it (ids)
  bool served = false;            // all m arrived
  bool done = false;              // service finished (or rejected)
  bool rejected = false;          // outside the domain / blocked / impossible: unserved, with `reason`
  std::string reason;
  std::optional<double> waiting_time;  // from `time` to the arrival of its m-th UAV
  std::string source;             // "scripted", "poisson" or "external"
};

struct MissionMetrics {
  int generated = 0, served = 0, unserved = 0, queued = 0;
  double mean_waiting_time = 0.0, p95_waiting_time = 0.0;
  double min_separation = 0.0;    // smallest centre-to-centre distance seen so far (m)
  int separation_violations = 0;
  // The same judged at every 1 ms physics step (sim/separation_watch.hpp): the pair-steps closer than the
  // separation (exact), and the smallest distance (exact wherever it is below separation + 1 cm).
  double min_separation_1khz = 0.0;
  std::int64_t separation_steps_below = 0;
  double distance_flown = 0.0;
  int stalls = 0;           // UAVs on their way to a slot that made no progress for a while
  int stalls_resolved = 0;  // of them, those that reached their slot afterwards
  int stalls_sequenced = 0;  // times a stalled event's UAVs were sent in one at a time (docs/liveness.md)
  int stalls_yielded = 0;    // times an event gave way to an older one whose slots crowd it (docs/liveness.md)
  int stalls_respaced = 0;  // times a stalled event's slots were placed again further apart
  int stall_rejections = 0;  // events rejected because their UAVs stayed stalled (group::kStallLimit reports)
  int planning_failures = 0;  // goals no path could be planned to (the UAV then held where it was)
  // What the vehicles' supervisors did (individual/control/supervisor.hpp): watchdog holds, watchdog
  // landings and tumble cuts (each a failure to the Group System), and vehicles flagged degraded.
  int supervisor_holds = 0, supervisor_landings = 0, supervisor_cuts = 0, degraded_uavs = 0;
  double real_time_factor = 0.0;  // simulated seconds per wall second, so far
};

// The responsibility regions Z^1..Z^M of the free UAVs at their current coverage targets, with vehicle
// indices into the mission's vehicle list (see group::ResponsibilityRegions).
using RegionsView = group::ResponsibilityRegions;

struct MissionOptions {
  CoveragePolicy policy = CoveragePolicy::paper;
  bool record_trajectory = true;  // keep samples for trajectory.csv (50 Hz)
  // Keep every flight to an event's slot (flight_log.hpp) for wait_breakdown(); memory grows with the
  // number of events, so it is off by default (the live ground station runs without end).
  bool record_flights = false;
  // An event at the head of the queue that needs more UAVs than are free: true takes the free ones now
  // and holds them at their slots; false (default) takes none until enough are free at once, while the
  // free UAVs keep re-covering. Measured in docs/mission.md: equal at moderate load, and under overload
  // waiting cut the mean waiting time by a quarter, so waiting is the default.
  bool hold_partial = false;
  // Overrides the scenario's duration (simulated seconds), e.g. for a short check of a long scenario.
  std::optional<double> duration;
  // Threads that step the in-process fleet's flight stacks (sim/local_fleet.hpp); 0: every hardware
  // thread. Any number flies the same mission, bit for bit (tests/sim/threads_test.cpp).
  int threads = 1;
};

// Wall-clock seconds spent per block so far (for the progress line and the benchmark; never part of a
// result file, which must not depend on the machine).
struct BlockTimes {
  double dynamics = 0.0;    // flight stacks: attitude/position PID, mixer and rigid-body physics at 1 kHz
  double following = 0.0;   // path followers (100 Hz)
  double avoidance = 0.0;   // the safety filter (100 Hz)
  double planning = 0.0;    // grid A* and shortcuts for new goals
  double coverage = 0.0;    // re-coverage: descent, separation, target assignment
  double dispatch = 0.0;    // Event Handling: travel fields, slot assignment
  double metrics = 0.0;     // separation checks and trajectory samples (50 Hz)
  int recoverage_calls = 0; // descent batches run by re-coverage
  double recoverage = 0.0;  // of `coverage`: those batches alone (the initial optimisation excluded)
  double total = 0.0;       // everything inside advance()
};

class Mission {
 public:
  Mission(const Scenario& scenario, const MissionOptions& options);
  // The same mission with its Individual Systems behind `fleet` (one process per UAV, say:
  // bridge/remote_fleet.hpp) instead of in this process. Its vehicles are the scenario's, in order.
  Mission(const Scenario& scenario, const MissionOptions& options, std::unique_ptr<FleetLink> fleet);
  ~Mission();
  Mission(const Mission&) = delete;
  Mission& operator=(const Mission&) = delete;

  // An event from outside (the ground station's POST /api/events). Validated first: outside the
  // domain, in a blocked cell, uavs < 1 or above the fleet size throws ef::InputError with the reason,
  // and nothing changes. Otherwise it appears at the current time and its id is returned.
  int submit_event(const Vec3& position, int uavs);
  // Toggles a UAV's failure (fault injection): a failed UAV lands where it is, its work is handed on.
  void set_failed(int vehicle, bool failed);

  // Advances the simulation by `seconds` of simulated time (whole physics steps).
  void advance(double seconds);
  double time() const;
  // True when the scenario's duration has passed, or (without a duration) every event is done and no
  // more scripted or Poisson events will come.
  bool finished() const;

  const Scenario& scenario() const;
  std::vector<VehicleView> vehicles() const;
  std::vector<EventView> events() const;
  MissionMetrics metrics() const;
  RegionsView regions() const;
  // The same, shared: no copy of the owners (12 MB at 1000 x 1000 cells and three levels).
  std::shared_ptr<const RegionsView> shared_regions() const;
  // Their version, without a copy (it changes whenever regions() would differ).
  std::uint64_t regions_version() const;

  // Additions beyond the ground station's contract:
  // The coverage bound: J_exp with travel-time cost f_i(x) = x / max_speed for the whole fleet at its
  // optimal positions, divided by the total event rate: the expected waiting time of an ideal free fleet.
  double coverage_bound() const;
  // The 50 Hz samples kept so far (empty when options.record_trajectory is false).
  const std::vector<TrajectorySample>& trajectory() const;
  // The flights to events' slots kept so far (empty when options.record_flights is false), and the
  // served events' waits split into parts from them (wait_breakdown.hpp; zero events when off).
  const std::vector<Flight>& flights() const;
  WaitModel wait_model() const;
  WaitBreakdown wait_breakdown() const;
  BlockTimes block_times() const;
  // The policy and queue rule this mission runs with.
  const MissionOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ef::sim
