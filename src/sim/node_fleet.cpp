// One VehicleNode per UAV, in memory (node_fleet.hpp).
#include "sim/node_fleet.hpp"

#include "sim/local_fleet.hpp"

namespace ef::sim {

NodeFleet::NodeFleet(const Scenario& sc, std::shared_ptr<const FreeSpace> space,
                     const avoidance::AvoidanceConfig& avoidance, int steps_per_period)
    : MirroredFleet(vehicle_ids(sc), vehicle_starts(sc), steps_per_period) {
  nodes_.reserve(sc.vehicles.size());
  for (std::size_t v = 0; v < sc.vehicles.size(); ++v) {
    nodes_.emplace_back(sc, v, space, avoidance);
    set_mirror(v, nodes_.back().status());
  }
}

std::unique_ptr<FleetLink> node_fleet(const Scenario& sc) {
  return std::make_unique<NodeFleet>(sc, mission_space(sc), mission_avoidance(sc), kStepsPerControlPeriod);
}

std::vector<PeriodAccount> NodeFleet::exchange(double t, const std::vector<VehicleCommand>& commands) {
  for (const auto& c : commands) nodes_.at(static_cast<std::size_t>(c.vehicle)).apply(c);
  std::vector<avoidance::NeighbourMessage> messages;
  for (auto& node : nodes_)
    if (auto m = node.begin_period()) messages.push_back(*m);
  std::vector<PeriodAccount> out;
  out.reserve(nodes_.size());
  for (auto& node : nodes_) out.push_back(node.finish_period(t, messages, steps_per_period()));
  return out;
}

}  // namespace ef::sim
