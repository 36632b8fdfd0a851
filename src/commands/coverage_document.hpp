// `eventfleet coverage` (cli.md) without its printing: the Coverage module optimising the fleet's
// positions, and the --json document of the result.
#pragma once

#include <filesystem>

#include <nlohmann/json.hpp>

#include "core/scenario.hpp"
#include "group/coverage/coverage_problem.hpp"
#include "group/coverage/optimiser.hpp"

namespace ef::commands {

struct CoverageRequest {
  int max_iterations = coverage::OptimiserOptions{}.max_iterations;
  double tolerance = coverage::OptimiserOptions{}.tolerance;
  int starts = coverage::OptimiserOptions{}.starts;
  int threads = 0;  // threads of the cost kernel; 0: one per hardware thread (the result is the same)
};

struct CoverageRun {
  coverage::CoverageProblem problem;
  coverage::CoverageResult result;
  nlohmann::json document;  // {"positions", "cost", "iterations", "cost_history", "converged", "start", "levels"}
};

// Throws InputError (naming the option: --max-iterations, --tolerance, --starts, --threads) on a bad request.
CoverageRun run_coverage(const Scenario& scenario, const CoverageRequest& request);
// The Fig. 3 figure of a run: DIR/coverage.png and .svg (regions Z^1, the paths from start to end).
void write_coverage_out(const std::filesystem::path& dir, const Scenario& scenario, const CoverageRun& run);

}  // namespace ef::commands
