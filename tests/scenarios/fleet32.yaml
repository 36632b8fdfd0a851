# 32 UAVs in multi-uav's area, at ten times its event rates for 30 s: 33 DDS participants on one host, past
# Cyclone's default participant limit (tests/bridge/fleet_cli_test.cpp).
version: 1
name: fleet32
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
fleet: {count: 32}
vehicle:
  separation: 0.5
  max_speed: 1.0
service_time: 5.0
events:
  poisson: {until: 30}
duration: 40
