# What the ground knows of one UAV at the end of a control period.
FlightState state
bool airborne
bool landing_or_landed
bool link_up
bool degraded
uint8 verdict       # 0 nominal, 1 holding, 2 landing, 3 cut
bool has_goal
VehicleCommand goal
float64 distance_to_goal
int32 planning_failures
geometry_msgs/Point[] path
