# The ground station the server fuzzers talk to (fuzz/station_fixture.cpp): small, so that a reset or a
# load, which the fuzzers find, optimises the coverage in milliseconds even under the sanitizers.
version: 1
name: fuzz-station
seed: 1
domain:
  bounds: [[0, 4], [0, 4]]
  cells: [8, 8]
  obstacles:
    - {min: [1.6, 1.6], max: [2.4, 2.4]}
demand:
  - {uavs: 1, rate: 0.02, density: uniform}
  - {uavs: 2, rate: 0.01, density: uniform}
fleet:
  vehicles:
    - {id: uav1, start: [0.5, 0.5]}
    - {id: uav2, start: [3.5, 0.5]}
service_time: 1.0
