# The start of one control period in lock-step simulation, with the commands since the last one.
uint64 period
float64 time
VehicleCommand[] commands
