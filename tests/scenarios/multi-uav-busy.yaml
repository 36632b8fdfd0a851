# scenarios/multi-uav.yaml at ten times its event rates for 100 s: events enough for a UAV process to be
# killed and started again in the middle of them (tests/bridge/fleet_cli_test.cpp).
version: 1
name: multi-uav-busy
seed: 3
domain:
  bounds: [[0, 20], [0, 20]]
  cells: [100, 100]
  altitude: 1.0
demand:
  - {uavs: 1, rate: 0.02, density: uniform}
  - uavs: 2
    rate: 0.06
    density:
      gaussians:
        - {mean: [5, 14], sigma: [3, 3], weight: 1.0}
        - {mean: [15, 6], sigma: [3, 3], weight: 1.0}
  - uavs: 3
    rate: 0.04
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
  poisson: {until: 100}
duration: 130
