# The README's geodesic table (issue 16): scenarios/fleet20-obstacles.yaml with Euclidean and geodesic
# coverage, under the paper and lloyd policies, 8 seeds each.
#   eventfleet sweep scenarios/sweeps/geodesic-fleet20.yaml --out out/geodesic-fleet20
version: 1
scenario: ../fleet20-obstacles.yaml
policies: [paper, lloyd]
seeds: {from: 1, count: 8}
vary:
  cost.distance: [euclidean, geodesic]
