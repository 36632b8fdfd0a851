# Nine UAVs; at t = 15 s four events within 0.5 m of each other need the whole fleet at once, then a
# Poisson stream goes on (issue "live and safe": the plain rings overlapped and the fleet deadlocked).
version: 1
name: crowded-four
seed: 7
domain:
  bounds: [[0, 12], [0, 12]]
  cells: [60, 60]
  altitude: 1.0
demand:
  - {uavs: 1, rate: 0.01, density: uniform}
  - {uavs: 2, rate: 0.01, density: uniform}
  - {uavs: 3, rate: 0.005, density: uniform}
fleet:
  vehicles:
    - {id: uav1, start: [1, 1]}
    - {id: uav2, start: [2, 1]}
    - {id: uav3, start: [3, 1]}
    - {id: uav4, start: [1, 2]}
    - {id: uav5, start: [2, 2]}
    - {id: uav6, start: [3, 2]}
    - {id: uav7, start: [1, 3]}
    - {id: uav8, start: [2, 3]}
    - {id: uav9, start: [3, 3]}
vehicle:
  separation: 0.5
  max_speed: 1.0
service_time: 5.0
events:
  poisson: {until: 600}
  scripted:
    - {time: 15, position: [6.0, 6.0], uavs: 3}
    - {time: 15, position: [6.3, 6.1], uavs: 2}
    - {time: 15, position: [6.1, 6.35], uavs: 2}
    - {time: 15, position: [5.8, 6.25], uavs: 2}
duration: 700
