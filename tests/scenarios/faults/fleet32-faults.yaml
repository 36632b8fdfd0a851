# 32 UAVs (tests/scenarios/fleet32.yaml's area and rates) with every kind of fault at once: light
# turbulence and a gust, 5 mm position noise, a UAV that lands, a link lost for 4 s and one for good, a
# rotor lost and a weak one. The fleet is large enough that its flight stacks step in several parts on
# several threads (tests/sim/threads_test.cpp: the same mission, bit for bit, on 1, 2 and 3 threads).
version: 1
name: fleet32-faults
seed: 5
domain:
  bounds: [[0, 20], [0, 20]]
  cells: [100, 100]
  altitude: 1.0
demand:
  - {uavs: 1, rate: 0.05, density: uniform}
  - uavs: 2
    rate: 0.1
    density:
      gaussians:
        - {mean: [5, 14], sigma: [3, 3], weight: 1.0}
        - {mean: [15, 6], sigma: [3, 3], weight: 1.0}
  - uavs: 3
    rate: 0.05
    density:
      gaussians:
        - {mean: [14, 15], sigma: [3, 3], weight: 1.0}
fleet: {count: 32}
vehicle:
  separation: 0.5
  max_speed: 1.0
service_time: 3.0
events:
  poisson: {until: 15}
duration: 20
sensing: {position_noise: 0.005}
wind:
  turbulence: light
  gusts: [{time: 6, direction: [1, 1], speed: 2, duration: 1}]
failures:
  - {vehicle: uav3, time: 4, kind: land}
  - {vehicle: uav7, time: 5, kind: link, duration: 4}
  - {vehicle: uav11, time: 6, kind: link}
  - {vehicle: uav15, time: 7, kind: rotor, rotor: 2, efficiency: 0}
  - {vehicle: uav19, time: 8, kind: rotor, rotor: 4, efficiency: 0.5}
