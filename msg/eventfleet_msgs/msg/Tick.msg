# The start of one control period in lock-step simulation, with the commands since the last one.
uint64 period
uint32 revision
float64 time
uint32[] members
VehicleCommand[] commands
