# Replay: eventfleet track tests/track/crossings/crossing-574-arrival.yaml --out DIR. The command runs to the
# longest path / min_speed + 30 s, so uav4 reports completed; its trajectory.csv shows it first within
# arrival_radius (0.1 m) of its goal at 8.81 s, past 3x its straight-line time (7.883 s): it comes within
# 0.13 m at 5.5 s and is pushed back to 0.3 m by uav3 passing 0.6-0.7 m away (uav3's goal is 0.67 m from its own).
# Random crossing, seed 574, N = 5, square 4.472 m (tests/track/crossing_generator.hpp)
# arrival: 1 of 5 late: uav4 at 8.810 s (3x 7.883 s)
version: 1
name: crossing-seed-574
domain:
  bounds: [[-1, 6], [-1, 6]]
  cells: [70, 70]
  altitude: 1
demand:
  - {uavs: 1, rate: 1.0, density: uniform}
fleet:
  vehicles:
    - {id: uav0, start: [0.552, 1.71]}
    - {id: uav1, start: [1.233, 4.387]}
    - {id: uav2, start: [2.225, 0.884]}
    - {id: uav3, start: [0.287, 3.948]}
    - {id: uav4, start: [4.34, 3.927]}
vehicle:
  model: crazyflie2
  layout: x
  separation: 0.5
  max_speed: 1
  min_speed: 0.3
  curvature_gain: 0.15
  switch_distance: 0.1
  arrival_radius: 0.1
paths:
  - vehicle: uav0
    waypoints: [[0.552, 1.71, 1], [3.041, 2.615, 1]]
  - vehicle: uav1
    waypoints: [[1.233, 4.387, 1], [0.995, 1.866, 1]]
  - vehicle: uav2
    waypoints: [[2.225, 0.884, 1], [4.195, 2.037, 1]]
  - vehicle: uav3
    waypoints: [[0.287, 3.948, 1], [3.093, 1.656, 1]]
  - vehicle: uav4
    waypoints: [[4.34, 3.927, 1], [2.529, 2.023, 1]]
