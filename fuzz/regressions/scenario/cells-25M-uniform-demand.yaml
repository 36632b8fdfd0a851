# expectn (36 + 16 M bo
version: 1
domain: {bounds: [[0, 1000], [0, 5]], cells: [050000, 500]}
demand: [{uavs: 1, rate: 1, density: uniform}]
fleet: {count: 2}
