# multi-uav in light turbulence with 5 mm position noise (issue 12's goal; README, "Faults"): with faults the
# rings are spaced by the widened safety distance (docs/avoidance.md, "Faults").
# Events that mostly need two or three UAVs (a load to carry together, a site to inspect from several
# sides), at low load: the fleet is almost always fully free when an event appears. This is where the
# paper's multi-density coverage should beat the classical one (policy lloyd), which spreads the UAVs
# as if every event needed one.
version: 1
name: multi-uav-turbulence
seed: 3
domain:
  bounds: [[0, 20], [0, 20]]
  cells: [100, 100]
  altitude: 1.0
demand:
  - {uavs: 1, rate: 0.002, density: uniform}
  - uavs: 2
    rate: 0.006
    density:
      gaussians:
        - {mean: [5, 14], sigma: [3, 3], weight: 1.0}
        - {mean: [15, 6], sigma: [3, 3], weight: 1.0}
  - uavs: 3
    rate: 0.004
    density:
      gaussians:
        - {mean: [14, 15], sigma: [3, 3], weight: 1.0}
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
vehicle:
  separation: 0.5
  max_speed: 1.0
service_time: 5.0
events:
  poisson: {until: 1800}
duration: 1860
sensing: {position_noise: 0.005}
wind: {turbulence: light}
