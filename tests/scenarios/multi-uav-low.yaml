# Low load for the waiting-time study (docs/mission.md, "Where the waiting time goes"): multi-uav.yaml
# with every demand rate divided by 4 (0.003 events/s in all, one every 333 s on average) and events for
# 7200 s, so that one seed gives about as many events as multi-uav.yaml's 1800 s. An event keeps its UAVs
# for its wait plus service_time (about 12 s) and the fleet re-covers within a few seconds more, so the
# chance that an event appears while another is open is about 1 - exp(-0.003 x 15) = 4 % (multi-uav:
# 17 %): the fleet is free at its coverage positions when an event appears, as the coverage bound assumes.
version: 1
name: multi-uav-low
seed: 3
domain:
  bounds: [[0, 20], [0, 20]]
  cells: [100, 100]
  altitude: 1.0
demand:
  - {uavs: 1, rate: 0.0005, density: uniform}
  - uavs: 2
    rate: 0.0015
    density:
      gaussians:
        - {mean: [5, 14], sigma: [3, 3], weight: 1.0}
        - {mean: [15, 6], sigma: [3, 3], weight: 1.0}
  - uavs: 3
    rate: 0.001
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
  poisson: {until: 7200}
duration: 7260
