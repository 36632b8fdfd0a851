# Two 3-UAV events 0.46 m apart appear together: their plain slot rings (radius 0.29 m) overlap, so
# without the slot rule no UAV can reach its slot without breaking the separation (issue "live and safe").
version: 1
name: crowded-pair
seed: 2
domain:
  bounds: [[0, 10], [0, 10]]
  cells: [50, 50]
  altitude: 1.0
demand:
  - {uavs: 3, rate: 0.001, density: uniform}
fleet:
  vehicles:
    - {id: uav1, start: [1, 1]}
    - {id: uav2, start: [9, 1]}
    - {id: uav3, start: [1, 9]}
    - {id: uav4, start: [9, 9]}
    - {id: uav5, start: [5, 1]}
    - {id: uav6, start: [5, 9]}
vehicle:
  separation: 0.5
  max_speed: 1.0
service_time: 5.0
events:
  scripted:
    - {time: 20, position: [5, 5], uavs: 3}
    - {time: 20, position: [5.46, 5], uavs: 3}
    - {time: 60, position: [2, 2], uavs: 2}
duration: 200
