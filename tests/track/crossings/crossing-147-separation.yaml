# Replay: eventfleet track tests/track/crossings/crossing-147-separation.yaml (expect min separation 0.485 m)
# uav9 and uav12 side by side at 5.8-7.0 s, both heading to -x -y, uav12 0.2-0.45 m lower (the vertical way out).
# Random crossing, seed 147, N = 15, square 7.746 m (tests/track/crossing_generator.hpp)
# separation: min separation 0.4855 m, 1044 steps of 1 ms below 0.5 m
version: 1
name: crossing-seed-147
domain:
  bounds: [[-1, 9], [-1, 9]]
  cells: [100, 100]
  altitude: 1
demand:
  - {uavs: 1, rate: 1.0, density: uniform}
fleet:
  vehicles:
    - {id: uav0, start: [7.578, 0.152]}
    - {id: uav1, start: [2.381, 3.519]}
    - {id: uav2, start: [0.718, 2.405]}
    - {id: uav3, start: [1.588, 7.224]}
    - {id: uav4, start: [4.246, 1.135]}
    - {id: uav5, start: [1.439, 1.171]}
    - {id: uav6, start: [2.305, 0.241]}
    - {id: uav7, start: [3.145, 5.652]}
    - {id: uav8, start: [6.536, 7.664]}
    - {id: uav9, start: [7.71, 3.752]}
    - {id: uav10, start: [0.297, 4.164]}
    - {id: uav11, start: [3.852, 1.625]}
    - {id: uav12, start: [7.595, 4.619]}
    - {id: uav13, start: [5.111, 3.465]}
    - {id: uav14, start: [2.423, 1.538]}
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
    waypoints: [[7.578, 0.152, 1], [7.446, 4.716, 1]]
  - vehicle: uav1
    waypoints: [[2.381, 3.519, 1], [0.399, 7.187, 1]]
  - vehicle: uav2
    waypoints: [[0.718, 2.405, 1], [5.587, 3.464, 1]]
  - vehicle: uav3
    waypoints: [[1.588, 7.224, 1], [1.5, 1.411, 1]]
  - vehicle: uav4
    waypoints: [[4.246, 1.135, 1], [1.224, 7.291, 1]]
  - vehicle: uav5
    waypoints: [[1.439, 1.171, 1], [5.926, 4.591, 1]]
  - vehicle: uav6
    waypoints: [[2.305, 0.241, 1], [0.179, 4.546, 1]]
  - vehicle: uav7
    waypoints: [[3.145, 5.652, 1], [7.484, 5.72, 1]]
  - vehicle: uav8
    waypoints: [[6.536, 7.664, 1], [6.338, 2.837, 1]]
  - vehicle: uav9
    waypoints: [[7.71, 3.752, 1], [0.478, 2.19, 1]]
  - vehicle: uav10
    waypoints: [[0.297, 4.164, 1], [4.314, 4.436, 1]]
  - vehicle: uav11
    waypoints: [[3.852, 1.625, 1], [2.807, 6.831, 1]]
  - vehicle: uav12
    waypoints: [[7.595, 4.619, 1], [0.325, 0.825, 1]]
  - vehicle: uav13
    waypoints: [[5.111, 3.465, 1], [1.524, 6.263, 1]]
  - vehicle: uav14
    waypoints: [[2.423, 1.538, 1], [2.859, 5.769, 1]]
