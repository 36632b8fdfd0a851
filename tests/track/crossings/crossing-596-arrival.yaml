# Random crossing, seed 596, N = 8, square 5.657 m (tests/track/crossing_generator.hpp)
# arrival: 1 of 8 late: uav6 at 8.728 s (3x 8.521 s); first found at 8.527 s
version: 1
name: crossing-seed-596
domain:
  bounds: [[-1, 7], [-1, 7]]
  cells: [80, 80]
  altitude: 1
demand:
  - {uavs: 1, rate: 1.0, density: uniform}
fleet:
  vehicles:
    - {id: uav0, start: [0.532, 5.537]}
    - {id: uav1, start: [4.695, 2.003]}
    - {id: uav2, start: [1.296, 4.727]}
    - {id: uav3, start: [1.336, 2.135]}
    - {id: uav4, start: [5.406, 0.328]}
    - {id: uav5, start: [3.317, 2.938]}
    - {id: uav6, start: [3.859, 0.93]}
    - {id: uav7, start: [0.953, 0.901]}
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
    waypoints: [[0.532, 5.537, 1], [1.519, 1.051, 1]]
  - vehicle: uav1
    waypoints: [[4.695, 2.003, 1], [0.468, 5.304, 1]]
  - vehicle: uav2
    waypoints: [[1.296, 4.727, 1], [5.327, 1.769, 1]]
  - vehicle: uav3
    waypoints: [[1.336, 2.135, 1], [3.532, 4.924, 1]]
  - vehicle: uav4
    waypoints: [[5.406, 0.328, 1], [1.178, 4.3, 1]]
  - vehicle: uav5
    waypoints: [[3.317, 2.938, 1], [0.336, 0.877, 1]]
  - vehicle: uav6
    waypoints: [[3.859, 0.93, 1], [2.5, 3.424, 1]]
  - vehicle: uav7
    waypoints: [[0.953, 0.901, 1], [4.973, 5.511, 1]]
