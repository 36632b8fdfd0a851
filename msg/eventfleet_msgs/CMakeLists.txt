# eventfleet_msgs as a ROS 2 package: `colcon build` in a workspace holding this folder, then
# `ros2 topic echo /eventfleet/reports` and the like. The DDS wire form of every message is
# src/bridge/idl/eventfleet_msgs/msg/<Type>.idl in the eventfleet repository.
cmake_minimum_required(VERSION 3.8)
project(eventfleet_msgs)
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(geometry_msgs REQUIRED)
rosidl_generate_interfaces(${PROJECT_NAME}
  msg/VehicleCommand.msg msg/Tick.msg msg/FlightState.msg msg/Setpoint.msg msg/Neighbour.msg
  msg/GoalOutcome.msg msg/VehicleStatus.msg msg/Report.msg msg/Heartbeat.msg
  DEPENDENCIES geometry_msgs)
ament_package()
