// The ground process's side of a fleet of UAV processes (sim/mirrored_fleet.hpp over DDS): it waits for
// every UAV process to join, then, once a control period, publishes the Tick with the commands and the
// simulated time (and rt/clock), and collects every UAV's Report. Lock-step: the periods follow the
// simulated clock, not the wall clock, so a run is deterministic per seed and flies the mission of `run`.
//
// A UAV whose heartbeats stop for 3 periods (5 s if none has come through since it joined) while its report
// is due is unreachable: the period is issued
// again without it (a Tick of a higher revision), and to the Group System's side it is a vehicle its
// watchdog landed (its work is handed on, it gets none). A UAV process that joins again later (a restart)
// is in service again once the mission restarts it: it is put hovering where the one before it was last
// seen, and flies on as a free UAV.
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "bridge/dds.hpp"
#include "bridge/heartbeats.hpp"
#include "bridge/messages.hpp"
#include "core/scenario.hpp"
#include "sim/mirrored_fleet.hpp"

namespace ef::bridge {

// Wall-clock figures of the lock-step (never part of a result): each period's round trip, from its Tick
// written to the last UAV's Report read, and the same for the periods whose Tick carried an event's goals
// (event to assignment: the goals are at the UAVs, planned, and acknowledged).
struct FleetStats {
  std::vector<double> round_trip;        // s, every period
  std::vector<double> event_round_trip;  // s, the periods that sent UAVs to an event
  int unreachable = 0, rejoined = 0;
};

class RemoteFleet final : public sim::MirroredFleet {
 public:
  // Blocks until every vehicle of the scenario has joined (kJoinTimeout: BridgeError naming the missing).
  // `stats` (may be null) collects the lock-step's wall-clock figures.
  RemoteFleet(const Scenario& scenario, std::uint32_t domain, const std::string& session,
              std::shared_ptr<FleetStats> stats = nullptr);
  // Paced on the wall clock: period k starts no earlier than k periods' simulated time / `speed` after the
  // first (speed 1: wall time, as on hardware, `ground --speed 1`); 0: as fast as the UAVs answer.
  void pace(double speed) { pace_ = speed; }
  // Tells the UAV processes that the mission is over.
  ~RemoteFleet() override;

  void restart(std::size_t v, double altitude_z) override;
  // How often UAVs became unreachable, and joined again.
  int unreachable_count() const { return unreachable_count_; }
  int rejoin_count() const { return rejoin_count_; }

 protected:
  std::vector<sim::PeriodAccount> exchange(double t, const std::vector<sim::VehicleCommand>& commands) override;

 private:
  // Every vehicle's Report of `period` (the joining reports: period 0), in vehicle order.
  std::vector<sim::PeriodAccount> collect(std::uint64_t period, std::chrono::seconds timeout);
  void take_heartbeats();
  std::chrono::nanoseconds silence_limit(std::size_t v) const;
  void lose(std::size_t v, double t);
  Participant participant_;
  Writer<TickMsg> tick_;
  Writer<ClockMsg> clock_;
  Reader<ReportMsg> reports_;
  Reader<HeartbeatMsg> heartbeats_;
  Writer<HeartbeatMsg> heartbeat_out_;
  std::unique_ptr<Heartbeats> ground_beat_;  // the ground's own, from the first period on
  std::uint64_t period_ = 0;
  std::uint32_t revision_ = 0;             // of the current period's Tick
  double now_time_ = 0.0;                  // the current period's start
  std::vector<sim::VehicleCommand> commands_;  // the current period's
  std::chrono::nanoseconds heartbeat_;
  std::vector<std::uint8_t> members_;   // per vehicle: takes part in the lock-step
  std::vector<std::uint8_t> rejoined_;  // per vehicle: a new process joined, not yet put back in service
  std::vector<std::chrono::steady_clock::time_point> heard_;  // per vehicle: its last heartbeat
  std::vector<std::uint64_t> incarnation_;           // per vehicle: of the member's process (its hello's)
  std::vector<std::uint64_t> rejoined_incarnation_;  // per vehicle: of a new process waiting to fly
  std::vector<std::uint8_t> beating_;  // per vehicle: heard since it joined (before: silence_limit's 5 s)
  int unreachable_count_ = 0, rejoin_count_ = 0;
  std::shared_ptr<FleetStats> stats_;
  double pace_ = 0.0;
  std::optional<std::chrono::steady_clock::time_point> pace_origin_;  // wall time of simulated time 0
};

}  // namespace ef::bridge
