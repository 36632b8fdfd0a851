// One UAV as its own process (`eventfleet uav SCENARIO --id X`): its VehicleNode (sim/vehicle_node.hpp)
// on DDS. It joins once it hears the ground process and every other UAV, then, for each Tick: applies its
// commands, publishes its Neighbour message, waits for every other UAV's, finishes the period (its
// avoidance, its arrival, its 1 ms steps), and publishes its Report and its pose (rt/<id>/pose). It ends
// at the ground's end Tick, or with a BridgeError when the ground or a peer stays silent (kPeriodTimeout).
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "core/scenario.hpp"

namespace ef::bridge {

struct UavProcessOptions {
  std::uint32_t domain = 0;
  std::string session;  // the fleet's partition (topics.hpp); empty: none
  // The Crazyswarm2 backend (crazyflie_link.hpp): the name (ROS namespace) of the Crazyflie that flies this
  // vehicle. Empty: the simulated vehicle. The Crazyflie must be hovering within kStartTolerance of the
  // vehicle's start when the process starts (taken off and flown there by Crazyswarm2's own services).
  std::string crazyflie;
};

inline constexpr double kStartTolerance = 0.5;  // m
// A Crazyflie whose pose is not heard for this long is lost to its process, which ends (BridgeError): the
// ground finds it unreachable and hands its work on, and the Crazyflie's own commander watchdog, without
// set-points, levels it and stops its motors (Crazyflie firmware, commander.h: 0.5 s and 2 s).
inline constexpr std::chrono::milliseconds kPoseSilence{1000};

// Returns the number of control periods flown.
std::uint64_t run_uav_process(const Scenario& scenario, const std::string& id, const UavProcessOptions& options);

}  // namespace ef::bridge
