// The DDS topics of a fleet of processes (cli.md, `eventfleet fleet`): ROS 2 names (rt/ + the ROS name).
//   rt/<id>/pose            geometry_msgs/PoseStamped  every UAV, once a control period (sensor-data QoS)
//   rt/clock                rosgraph_msgs/Clock        the ground process: the simulated time (ROS 2's /clock)
//   rt/eventfleet/tick      eventfleet_msgs/Tick       the ground process: a control period starts, commands
//   rt/eventfleet/neighbours eventfleet_msgs/Neighbour every UAV: its message for the others' avoidance
//   rt/eventfleet/reports   eventfleet_msgs/Report     every UAV: its account of the period
//   rt/eventfleet/heartbeats eventfleet_msgs/Heartbeat every UAV: alive, every heartbeat period
// The three lock-step topics live in the DDS partition of one fleet's session, so that two fleets on one
// domain keep apart; poses and the clock are in no partition, where any ROS 2 node sees them.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace ef::bridge {

inline std::string pose_topic(const std::string& id) { return "rt/" + id + "/pose"; }
inline const char* const kClockTopic = "rt/clock";
inline const char* const kTickTopic = "rt/eventfleet/tick";
inline const char* const kNeighbourTopic = "rt/eventfleet/neighbours";
inline const char* const kReportTopic = "rt/eventfleet/reports";
inline const char* const kHeartbeatTopic = "rt/eventfleet/heartbeats";

// The heartbeat period (wall time): EVENTFLEET_HEARTBEAT_PERIOD seconds, default 0.25. A UAV unheard for 3
// periods (0.75 s) is unreachable. Measured on this 2-core machine: with 20 UAV processes beside a build,
// 0.1 s (0.3 s unheard) took a live UAV for a dead one. A bad value throws InputError.
std::chrono::nanoseconds heartbeat_period();
inline constexpr int kMissedHeartbeats = 3;
inline std::string session_partition(const std::string& session) {
  return session.empty() ? std::string() : "eventfleet_" + session;
}

// A Tick with this period ends the mission: the UAV processes exit.
inline constexpr std::uint64_t kEndPeriod = ~std::uint64_t{0};

// How long a process waits for its peers to appear, and for one period's messages, before it gives up.
inline constexpr std::chrono::seconds kJoinTimeout{60};
inline constexpr std::chrono::seconds kPeriodTimeout{30};

}  // namespace ef::bridge
