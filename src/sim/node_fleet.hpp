// One VehicleNode per UAV in this process, their messages passed in memory (mirrored_fleet.hpp): the
// distributed fleet's logic without a transport. It must fly the mission of LocalFleet bit for bit
// (tests/sim/node_fleet_test.cpp), which is what makes `eventfleet fleet` the mission of `run`.
#pragma once

#include <memory>
#include <vector>

#include "sim/mirrored_fleet.hpp"
#include "sim/vehicle_node.hpp"

namespace ef::sim {

class NodeFleet final : public MirroredFleet {
 public:
  NodeFleet(const Scenario& scenario, std::shared_ptr<const FreeSpace> space,
            const avoidance::AvoidanceConfig& avoidance, int steps_per_period);

 protected:
  std::vector<PeriodAccount> exchange(double t, const std::vector<VehicleCommand>& commands) override;

 private:
  std::vector<VehicleNode> nodes_;
};

// A NodeFleet for a mission of the scenario (its walls and its filter's configuration, as the mission's).
std::unique_ptr<FleetLink> node_fleet(const Scenario& scenario);

}  // namespace ef::sim
