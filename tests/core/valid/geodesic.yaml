# cost.distance without cost.kind (squared by default), in a 2-D domain with an obstacle.
version: 1
domain:
  bounds: [[0, 4], [0, 4]]
  cells: [20, 20]
  obstacles:
    - {min: [1.0, 1.0], max: [1.5, 3.0]}
demand:
  - {uavs: 1, rate: 0.02, density: uniform}
fleet:
  vehicles:
    - {id: uav1, start: [0.2, 0.2]}
    - {id: uav2, start: [3.4, 0.2]}
cost: {distance: geodesic}
