# What one UAV tells the others for their collision avoidance in one control period.
uint64 period
uint32 vehicle
bool flying
FlightState state
Setpoint reference
bool passive
bool has_command
geometry_msgs/Vector3 command
