// `eventfleet coverage [SCENARIO]`: the Group System's Coverage module on its own (cli.md). Without
// a scenario it runs the built-in Fig. 3 scenario (scenarios/paper-fig3.yaml, embedded at build time).
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/builtin_scenarios.hpp"
#include "app/commands.hpp"
#include "core/error.hpp"
#include "scenario/load_scenario.hpp"
#include "group/coverage/coverage_cost.hpp"
#include "group/coverage/optimiser.hpp"
#include "commands/coverage_document.hpp"

namespace ef::app {

namespace {

struct CoverageArgs {
  std::string scenario;
  bool json = false;
  std::string out;
  commands::CoverageRequest request;
};

void run_coverage(const CoverageArgs& args) {
  const Scenario scenario = args.scenario.empty() ? parse_scenario(builtin_scenario("paper-fig3"), "(built-in paper-fig3)",
                                                                    std::filesystem::current_path())
                                                   : load_scenario(args.scenario);
  const int dims = scenario.grid.dims();
  const commands::CoverageRun run = commands::run_coverage(scenario, args.request);
  const coverage::CoverageProblem& problem = run.problem;
  const coverage::CoverageResult& result = run.result;

  if (!args.out.empty()) {
    commands::write_coverage_out(args.out, scenario, run);
    std::cerr << "coverage: wrote " << (std::filesystem::path(args.out) / "coverage.png").string() << " and .svg\n";
  }

  if (args.json) {
    std::cout << run.document.dump() << "\n";
    return;
  }
  std::cout << fmt::format("coverage of {} ({} UAVs, M = {}, {} cells, cost {}{})\n",
                           scenario.name.empty() ? scenario.source : scenario.name, result.positions.size(),
                           problem.levels(), scenario.grid.size(),
                           scenario.cost == CostKind::squared ? "squared" : "travel_time",
                           scenario.distance == DistanceKind::geodesic ? ", geodesic distance" : "");
  std::cout << fmt::format("J = {:.10g} after {} iterations ({}), best of {} start(s): start {}\n", result.cost,
                           result.iterations, result.converged ? "converged" : "not converged", args.request.starts, result.start);
  for (std::size_t i = 0; i < result.positions.size(); ++i) {
    std::string coords;
    for (int d = 0; d < dims; ++d) coords += fmt::format("{}{:.4f}", d ? ", " : "", result.positions[i][d]);
    std::cout << fmt::format("  {:<10} ({})\n", scenario.vehicles[i].id, coords);
  }
}

}  // namespace

void add_coverage_command(CLI::App& root, int& exit_code) {
  auto args = std::make_shared<CoverageArgs>();
  auto* sub = root.add_subcommand("coverage", "Optimise the coverage positions of the fleet (paper section II)");
  sub->add_option("SCENARIO", args->scenario, "scenario file (default: the built-in Fig. 3 scenario)");
  sub->add_flag("--json", args->json, "print one JSON document on stdout");
  sub->add_option("--out", args->out, "folder for the Fig. 3 figure (coverage.png, coverage.svg)");
  sub->add_option("--max-iterations", args->request.max_iterations, "iterations per start")->capture_default_str();
  sub->add_option("--tolerance", args->request.tolerance, "converged when an iteration lowers J by at most T*J")
      ->capture_default_str();
  sub->add_option("--starts", args->request.starts, "runs: the fleet's starts plus S-1 seeded random starts")
      ->capture_default_str();
  sub->add_option("--threads", args->request.threads, "threads of the cost kernel (0: one per hardware thread; the result is the same for any)")
      ->capture_default_str();
  sub->callback([args, &exit_code] {
    run_coverage(*args);
    exit_code = 0;
  });
}

}  // namespace ef::app
