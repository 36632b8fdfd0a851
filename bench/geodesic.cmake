ef_bench(geodesic ef_coverage ef_core)
