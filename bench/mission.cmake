ef_bench(mission ef_sim ef_scenario)
