#include "commands/coverage_document.hpp"

#include <algorithm>
#include <cmath>
#include <thread>

#include "commands/point_json.hpp"
#include "core/error.hpp"
#include "group/coverage/coverage_cost.hpp"
#include "io/coverage_figure.hpp"

#include <fmt/format.h>

namespace ef::commands {

CoverageRun run_coverage(const Scenario& scenario, const CoverageRequest& request) {
  if (request.max_iterations < 0) throw InputError("--max-iterations: must be a whole number >= 0");
  if (!std::isfinite(request.tolerance) || request.tolerance < 0.0) throw InputError("--tolerance: must be a finite number >= 0");
  if (request.starts < 1) throw InputError("--starts: must be at least 1");
  if (request.threads < 0) throw InputError("--threads: must be a whole number >= 0 (0: every hardware thread)");
  CoverageRun run;
  run.problem = coverage::make_coverage_problem(scenario);
  std::vector<Vec3> start;
  for (const auto& v : scenario.vehicles) start.push_back(v.start);
  coverage::OptimiserOptions options;
  options.max_iterations = request.max_iterations;
  options.tolerance = request.tolerance;
  options.starts = request.starts;
  options.seed = scenario.seed;
  options.threads = request.threads > 0 ? request.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  run.result = coverage::optimise_coverage(run.problem, start, options);

  const int dims = scenario.grid.dims();
  nlohmann::json& doc = run.document;
  doc["positions"] = nlohmann::json::array();
  for (const auto& p : run.result.positions) doc["positions"].push_back(point_json(p, dims));
  doc["cost"] = run.result.cost;
  doc["iterations"] = run.result.iterations;
  doc["evaluations"] = run.result.evaluations;
  doc["cost_history"] = run.result.cost_history;
  doc["converged"] = run.result.converged;
  doc["start"] = run.result.start;  // which of the --starts runs won (0: the fleet's own starts)
  doc["levels"] = run.problem.levels();
  return run;
}

void write_coverage_out(const std::filesystem::path& dir, const Scenario& scenario, const CoverageRun& run) {
  const int dims = scenario.grid.dims();
  const auto& result = run.result;
  io::CoverageFigureData fig;
  fig.owner = coverage::responsibility_regions(run.problem, result.positions).owner;
  fig.paths.resize(result.positions.size());
  for (const auto& step : result.path)
    for (std::size_t i = 0; i < step.size(); ++i) fig.paths[i].push_back({step[i][0], dims >= 2 ? step[i][1] : 0.0});
  fig.title = fmt::format("{}: n = {}, M = {}, J = {:.6g} after {} iterations", scenario.name.empty() ? "coverage" : scenario.name,
                          result.positions.size(), run.problem.levels(), result.cost, result.iterations);
  io::write_coverage_figure(dir, "coverage", scenario.grid, fig);
}

}  // namespace ef::commands
