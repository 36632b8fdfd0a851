# A fleet of 20 over a 30 m x 30 m area with buildings: Poisson events needing one or two UAVs, one
# UAV failing mid-mission. Planned paths differ from straight lines here, so dispatch ranks the UAVs by
# the travel time along the path each would fly.
version: 1
name: fleet20-obstacles
seed: 5
domain:
  bounds: [[0, 30], [0, 30]]
  cells: [120, 120]
  altitude: 1.0
  obstacles:
    - {min: [6, 6], max: [12, 9]}
    - {min: [18, 4], max: [21, 14]}
    - {min: [8, 18], max: [11, 27]}
    - {min: [16, 20], max: [26, 23]}
cost: {kind: squared, distance: euclidean}   # geodesic: coverage around the buildings (README)
demand:
  - {uavs: 1, rate: 0.04, density: uniform}
  - uavs: 2
    rate: 0.015
    density:
      gaussians:
        - {mean: [22, 26], sigma: [4, 3], weight: 1.0}
        - {mean: [5, 13], sigma: [3, 4], weight: 0.5}
fleet:
  vehicles:
    - {id: uav1, start: [1, 1]}
    - {id: uav2, start: [2, 1]}
    - {id: uav3, start: [3, 1]}
    - {id: uav4, start: [4, 1]}
    - {id: uav5, start: [5, 1]}
    - {id: uav6, start: [1, 2]}
    - {id: uav7, start: [2, 2]}
    - {id: uav8, start: [3, 2]}
    - {id: uav9, start: [4, 2]}
    - {id: uav10, start: [5, 2]}
    - {id: uav11, start: [1, 3]}
    - {id: uav12, start: [2, 3]}
    - {id: uav13, start: [3, 3]}
    - {id: uav14, start: [4, 3]}
    - {id: uav15, start: [5, 3]}
    - {id: uav16, start: [1, 4]}
    - {id: uav17, start: [2, 4]}
    - {id: uav18, start: [3, 4]}
    - {id: uav19, start: [4, 4]}
    - {id: uav20, start: [5, 4]}
failures:
  - {vehicle: uav7, time: 300}
service_time: 10.0
events:
  poisson: {until: 900}
duration: 960
