// The DDS topics of a fleet of processes (cli.md, `eventfleet fleet`): ROS 2 names (rt/ + the ROS name).
//   rt/<id>/pose            geometry_msgs/PoseStamped  every UAV, once a control period (sensor-data QoS)
//   rt/clock                rosgraph_msgs/Clock        the ground process: the simulated time (ROS 2's /clock)
//   rt/eventfleet/tick      eventfleet_msgs/Tick       the ground process: a control period starts, commands
//   rt/eventfleet/neighbours eventfleet_msgs/Neighbour every UAV: its message for the others' avoidance
//   rt/eventfleet/reports   eventfleet_msgs/Report     every UAV: its account of the period
// The three lock-step topics live in the DDS partition of one fleet's session, so that two fleets on one
// domain keep apart; poses and the clock are in no partition, where any ROS 2 node sees them.
#pragma once

#include <chrono>
#include <string>

namespace ef::bridge {

inline std::string pose_topic(const std::string& id) { return "rt/" + id + "/pose"; }
inline const char* const kClockTopic = "rt/clock";
inline const char* const kTickTopic = "rt/eventfleet/tick";
inline const char* const kNeighbourTopic = "rt/eventfleet/neighbours";
inline const char* const kReportTopic = "rt/eventfleet/reports";
inline std::string session_partition(const std::string& session) {
  return session.empty() ? std::string() : "eventfleet_" + session;
}

// A Tick with this period ends the mission: the UAV processes exit.
inline constexpr std::uint64_t kEndPeriod = ~std::uint64_t{0};

// How long a process waits for its peers to appear, and for one period's messages, before it gives up.
inline constexpr std::chrono::seconds kJoinTimeout{60};
inline constexpr std::chrono::seconds kPeriodTimeout{30};

}  // namespace ef::bridge
