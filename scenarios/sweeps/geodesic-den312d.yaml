# The README's geodesic table on a map (issue 16): Moving AI's dao/den312d with Euclidean and geodesic
# coverage, under the paper and lloyd policies, 8 seeds each. Needs the outside data beside the
# repository (../shared/data; the scenario names the map by that path).
#   eventfleet sweep scenarios/sweeps/geodesic-den312d.yaml --out out/geodesic-den312d
version: 1
scenario: ../../tests/scenarios/geodesic/den312d.yaml
policies: [paper, lloyd]
seeds: {from: 1, count: 8}
vary:
  cost.distance: [euclidean, geodesic]
