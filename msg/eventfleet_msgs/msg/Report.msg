# One UAV's account of one control period to the ground process.
uint64 period
uint32 vehicle
uint64 incarnation
GoalOutcome[] goals
bool flying
bool changed
bool arrived
int32 arrival_event
geometry_msgs/Point arrival_position
geometry_msgs/Point[] steps
VehicleStatus status
