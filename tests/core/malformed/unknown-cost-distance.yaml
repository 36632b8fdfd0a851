# expect: cost.distance: 'manhattan' is not a distance (euclidean, geodesic)
version: 1
domain:
  bounds: [[0, 4], [0, 4]]
  cells: [20, 20]
  obstacles:
    - {min: [1.0, 1.0], max: [1.5, 3.0]}
demand:
  - uavs: 1
    rate: 0.02
    density: uniform
  - uavs: 2
    rate: 0.01
    density:
      gaussians:
        - {mean: [3.0, 1.0], sigma: [0.5, 0.5], weight: 1.0}
fleet:
  vehicles:
    - {id: uav1, start: [0.2, 0.2]}
    - {id: uav2, start: [0.4, 0.2]}
    - {id: uav3, start: [0.2, 0.4]}
cost: {kind: squared, distance: manhattan}
