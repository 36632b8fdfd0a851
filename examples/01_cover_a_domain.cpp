// Example 1: the Group System's Coverage module alone (paper section II-B). Where should the free UAVs
// wait so that the expected cost J_exp of the next event is least? Usage: 01_cover_a_domain [SCENARIO]
#include <fmt/format.h>

#include <vector>

#include "scenario/load_scenario.hpp"
#include "group/coverage/coverage_problem.hpp"
#include "group/coverage/optimiser.hpp"

int main(int argc, char** argv) {
  const ef::Scenario scenario =
      ef::load_scenario(argc > 1 ? argv[1] : EVENTFLEET_SOURCE_DIR "/scenarios/paper-fig3.yaml");

  // The densities phi_m of the events that need m UAVs, discretised on the scenario's grid.
  const ef::coverage::CoverageProblem problem = ef::coverage::make_coverage_problem(scenario);

  // Descend from where the UAVs start (and from random starts drawn from the scenario's seed).
  std::vector<ef::Vec3> start;
  for (const ef::VehicleSpec& vehicle : scenario.vehicles) start.push_back(vehicle.start);
  ef::coverage::OptimiserOptions options;
  options.seed = scenario.seed;
  const ef::coverage::CoverageResult result = ef::coverage::optimise_coverage(problem, start, options);

  for (std::size_t i = 0; i < result.positions.size(); ++i) {
    const ef::Vec3& p = result.positions[i];
    fmt::print("{}: ({:.3f}, {:.3f}, {:.3f})\n", scenario.vehicles[i].id, p[0], p[1], p[2]);
  }
  fmt::print("J_exp = {:.6g} (from {:.6g} at the starts), {} iterations, {}\n", result.cost,
             result.cost_history.front(), result.iterations, result.converged ? "converged" : "not converged");
  // The optimiser never raises the cost: a result above the start's would be a bug.
  return result.cost <= result.cost_history.front() ? 0 : 1;
}
