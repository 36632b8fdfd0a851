// One UAV as its own process (`eventfleet uav SCENARIO --id X`): its VehicleNode (sim/vehicle_node.hpp)
// on DDS. It joins once it hears the ground process and every other UAV, then, for each Tick: applies its
// commands, publishes its Neighbour message, waits for every other UAV's, finishes the period (its
// avoidance, its arrival, its 1 ms steps), and publishes its Report and its pose (rt/<id>/pose). It ends
// at the ground's end Tick, or with a BridgeError when the ground or a peer stays silent (kPeriodTimeout).
#pragma once

#include <cstdint>
#include <string>

#include "core/scenario.hpp"

namespace ef::bridge {

struct UavProcessOptions {
  std::uint32_t domain = 0;
  std::string session;  // the fleet's partition (topics.hpp); empty: none
};

// Returns the number of control periods flown.
std::uint64_t run_uav_process(const Scenario& scenario, const std::string& id, const UavProcessOptions& options);

}  // namespace ef::bridge
