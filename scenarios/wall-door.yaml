# Coverage that knows the walls (issue 16; docs/coverage.md, "Geodesic coverage"): two rooms split by a
# wall with a 1 m door at its top, uniform demand plus a hot spot in the right room beside the wall, so
# that the left room holds about a third of the demand. Geodesic coverage puts one UAV in the middle of
# the left room and two in the right one. With `distance: euclidean` a UAV stands beside the wall in the
# right room and owns a strip of the left room that it can reach only through the door.
version: 1
name: wall-door
seed: 3
domain:
  bounds: [[0, 12], [0, 6]]
  cells: [48, 24]
  altitude: 1.0
  obstacles:
    - {min: [5.8, 0], max: [6.2, 5]}   # the wall: cells with centres at x = 5.875 and 6.125, y < 5
demand:
  - uavs: 1
    rate: 0.1
    density:
      gaussians:
        - {mean: [6, 3], sigma: [100, 100], weight: 1.0}    # uniform, to 0.2 %
        - {mean: [7.8, 2.5], sigma: [1.5, 1.5], weight: 3.6}
cost:
  kind: travel_time
  distance: geodesic
fleet:
  vehicles:
    - {id: uav1, start: [1, 1.75]}
    - {id: uav2, start: [1, 3]}
    - {id: uav3, start: [1, 4.25]}
