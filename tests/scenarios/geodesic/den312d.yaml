# Issue 16's map-based mission: Moving AI's dao/den312d (65 x 81 cells, rooms joined by corridors;
# Sturtevant 2012, BioWare's Dragon Age map, not in this repository) at 0.5 m a cell, 10 UAVs, events of
# one and two UAVs. The path names the project's outside data as it lies beside the repository
# (../shared/data); tests/sim/geodesic_mission_test.cpp points it at EVENTFLEET_SHARED_DATA and skips
# without the data. The README's table runs it with distance euclidean and geodesic.
version: 1
name: den312d
seed: 1
domain:
  bounds: [[0, 32.5], [0, 40.5]]
  cells: [65, 81]
  altitude: 1.0
  map: ../../../../shared/data/movingai/maps/dao/den312d.map
cost: {kind: squared, distance: geodesic}
demand:
  - {uavs: 1, rate: 0.04, density: uniform}
  - {uavs: 2, rate: 0.015, density: uniform}
events:
  poisson: {until: 900}
duration: 1000
fleet:
  vehicles:
    - {id: uav1, start: [10.75, 19.25]}
    - {id: uav2, start: [11.75, 19.25]}
    - {id: uav3, start: [12.75, 19.25]}
    - {id: uav4, start: [13.75, 19.25]}
    - {id: uav5, start: [14.75, 19.25]}
    - {id: uav6, start: [15.75, 19.25]}
    - {id: uav7, start: [16.75, 19.25]}
    - {id: uav8, start: [17.75, 19.25]}
    - {id: uav9, start: [18.75, 19.25]}
    - {id: uav10, start: [19.75, 19.25]}
