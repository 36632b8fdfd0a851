# What became of a goal.
VehicleCommand goal
bool planned
bool same_flight
geometry_msgs/Point start
geometry_msgs/Point[] path
