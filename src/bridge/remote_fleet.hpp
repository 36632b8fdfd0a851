// The ground process's side of a fleet of UAV processes (sim/mirrored_fleet.hpp over DDS): it waits for
// every UAV process to join, then, once a control period, publishes the Tick with the commands and the
// simulated time (and rt/clock), and collects every UAV's Report. Lock-step: the periods follow the
// simulated clock, not the wall clock, so a run is deterministic per seed and flies the mission of `run`.
#pragma once

#include <memory>
#include <string>

#include "bridge/dds.hpp"
#include "bridge/messages.hpp"
#include "core/scenario.hpp"
#include "sim/mirrored_fleet.hpp"

namespace ef::bridge {

class RemoteFleet final : public sim::MirroredFleet {
 public:
  // Blocks until every vehicle of the scenario has joined (kJoinTimeout: BridgeError naming the missing).
  RemoteFleet(const Scenario& scenario, std::uint32_t domain, const std::string& session);
  // Tells the UAV processes that the mission is over.
  ~RemoteFleet() override;

 protected:
  std::vector<sim::PeriodAccount> exchange(double t, const std::vector<sim::VehicleCommand>& commands) override;

 private:
  // Every vehicle's Report of `period` (the joining reports: period 0), in vehicle order.
  std::vector<sim::PeriodAccount> collect(std::uint64_t period, std::chrono::seconds timeout);
  Participant participant_;
  Writer<TickMsg> tick_;
  Writer<ClockMsg> clock_;
  Reader<ReportMsg> reports_;
  std::uint64_t period_ = 0;
};

}  // namespace ef::bridge
