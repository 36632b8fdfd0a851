# A UAV process is alive (every heartbeat period of wall time).
uint32 vehicle
uint64 incarnation
uint64 period
