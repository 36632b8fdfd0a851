# One command to one UAV (a goal, a landing, a restart, its link, a rotor's efficiency).
uint32 vehicle
uint8 kind          # 0 goal, 1 land, 2 restart, 3 link, 4 rotor
uint8 goal_kind     # goal: 0 coverage, 1 event, 2 land
int32 event         # goal: the event served, else -1
geometry_msgs/Point position
bool has_hover
geometry_msgs/Point hover
float64 value       # restart: altitude; rotor: efficiency
int32 rotor
bool up
