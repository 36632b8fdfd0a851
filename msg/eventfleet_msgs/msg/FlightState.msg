# One vehicle's state (exact doubles).
float64 time
geometry_msgs/Point position
geometry_msgs/Vector3 velocity
float64[9] attitude  # body to inertial, row by row
geometry_msgs/Vector3 body_rates
