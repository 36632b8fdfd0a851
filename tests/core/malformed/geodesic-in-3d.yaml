# expect: cost.distance: geodesic needs a 2-D domain (this one has 3 dimensions)
version: 1
domain:
  bounds: [[0, 4], [0, 4], [0, 2]]
  cells: [8, 8, 4]
demand:
  - {uavs: 1, rate: 0.02, density: uniform}
fleet:
  vehicles:
    - {id: uav1, start: [0.5, 0.5, 1.0]}
cost: {distance: geodesic}
