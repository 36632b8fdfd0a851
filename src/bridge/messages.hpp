// The bridge's messages (idl/eventfleet_msgs, idl/geometry_msgs) to and from the blocks' value types
// (core/messages.hpp, sim/vehicle_node.hpp), doubles unchanged, so that the UAV processes fly the mission
// of one process bit for bit. A message to write owns the memory its sequences point into.
#pragma once

#include <string>
#include <vector>

#include "bridge/bridge_error.hpp"
#include "eventfleet_msgs/msg/Heartbeat.h"
#include "eventfleet_msgs/msg/Neighbour.h"
#include "eventfleet_msgs/msg/Report.h"
#include "eventfleet_msgs/msg/Tick.h"
#include "geometry_msgs/msg/PoseStamped.h"
#include "rosgraph_msgs/msg/Clock.h"
#include "individual/avoidance/vehicle_filter.hpp"
#include "sim/vehicle_node.hpp"

namespace ef::bridge {

using TickMsg = eventfleet_msgs_msg_dds__Tick_;
using NeighbourMsg = eventfleet_msgs_msg_dds__Neighbour_;
using ReportMsg = eventfleet_msgs_msg_dds__Report_;
using PoseStampedMsg = geometry_msgs_msg_dds__PoseStamped_;
using ClockMsg = rosgraph_msgs_msg_dds__Clock_;

using HeartbeatMsg = eventfleet_msgs_msg_dds__Heartbeat_;

// A Tick to write.
struct TickOut {
  TickMsg msg{};
  std::vector<eventfleet_msgs_msg_dds__VehicleCommand_> commands;
  std::vector<std::uint32_t> members;
  TickOut(std::uint64_t period, std::uint32_t revision, double time, const std::vector<sim::VehicleCommand>& commands,
          const std::vector<std::uint8_t>& members);
  TickOut(const TickOut&) = delete;
};
// Whether `vehicle` takes part in a Tick's period.
bool is_member(const TickMsg& msg, std::size_t vehicle);
// How many take part.
std::size_t member_count(const TickMsg& msg);
// The commands of a Tick read, for one vehicle (or all: vehicle < 0). A malformed command throws.
std::vector<sim::VehicleCommand> commands_of(const TickMsg& msg, int vehicle, std::size_t fleet_size);

NeighbourMsg neighbour_msg(std::uint64_t period, std::size_t vehicle, const std::optional<avoidance::NeighbourMessage>& m);
avoidance::NeighbourMessage neighbour_of(const NeighbourMsg& msg);

// A Report to write.
struct ReportOut {
  ReportMsg msg{};
  std::vector<eventfleet_msgs_msg_dds__GoalOutcome_> goals;
  std::vector<std::vector<geometry_msgs_msg_dds__Point_>> goal_paths;
  std::vector<geometry_msgs_msg_dds__Point_> steps, path;
  ReportOut(std::uint64_t period, std::size_t vehicle, const sim::PeriodAccount& account);
  ReportOut(const ReportOut&) = delete;
};
sim::PeriodAccount account_of(const ReportMsg& msg);

// ROS 2 time from simulated seconds.
builtin_interfaces_msg_dds__Time_ ros_time(double seconds);
// A vehicle's pose as a ROS 2 PoseStamped (frame "world", ENU as the mission's flight frame).
PoseStampedMsg pose_msg(const VehicleState& state, double time);

}  // namespace ef::bridge
