// `eventfleet plan` (cli.md): one path on a scenario's grid, or the Moving AI benchmark mode.
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/commands.hpp"
#include "core/error.hpp"
#include "core/movingai.hpp"
#include "scenario/load_scenario.hpp"
#include "individual/planning/grid_planner.hpp"
#include "individual/planning/line_of_sight.hpp"
#include "io/plan_figure.hpp"

namespace ef::app {

namespace {

using planning::Cell;
using planning::GridPlanner;

// "X,Y[,Z]" with exactly `dims` finite numbers.
Vec3 parse_point(const std::string& text, int dims, const std::string& option) {
  const char* names[] = {"X", "X,Y", "X,Y,Z"};
  std::vector<double> values;
  std::size_t begin = 0;
  for (;;) {
    const std::size_t comma = text.find(',', begin);
    const std::string part = text.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin);
    char* end = nullptr;
    const double v = std::strtod(part.c_str(), &end);
    if (part.empty() || end != part.c_str() + part.size() || !std::isfinite(v))
      throw InputError(fmt::format("{}: '{}' is not a point {} of finite numbers", option, text, names[dims - 1]));
    values.push_back(v);
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  if (static_cast<int>(values.size()) != dims)
    throw InputError(fmt::format("{}: the domain is {}-D: give {} ({} numbers), not '{}'", option, dims, names[dims - 1],
                                 dims, text));
  Vec3 p = Vec3::Zero();
  for (int d = 0; d < dims; ++d) p[d] = values[static_cast<std::size_t>(d)];
  return p;
}

nlohmann::json point_json(const Vec3& p, int dims) {
  nlohmann::json a = nlohmann::json::array();
  for (int d = 0; d < dims; ++d) a.push_back(p[d]);
  return a;
}

std::vector<std::array<double, 2>> figure_points(const Grid& grid, const std::vector<Cell>& cells) {
  std::vector<std::array<double, 2>> points;
  for (const Cell& c : cells) {
    const Vec3 p = grid.centre(c);
    points.push_back({p[0], p[1]});
  }
  return points;
}

int plan_on_scenario(const std::string& scenario_file, const std::string& from, const std::string& to, bool json,
                     const std::string& out_dir) {
  const Scenario scenario = load_scenario(scenario_file);
  const Grid& grid = scenario.grid;
  const int dims = grid.dims();
  if (!out_dir.empty() && dims != 2) throw InputError(fmt::format("--out: the figure needs a 2-D domain (this one is {}-D)", dims));
  if (!out_dir.empty()) prepare_out_dir(out_dir);
  GridPlanner planner(grid);
  const Cell goal = planner.snap(parse_point(to, dims, "--to"), "--to");

  // Without --from: every vehicle of the fleet from its start, in fleet order, each among its shortest
  // paths taking the one that overlaps least with those planned before it (the paper's Fig. 6,
  // ERRATA note 10).
  struct Planned {
    std::string id;
    planning::PlanResult result;
  };
  std::vector<Planned> planned;
  if (from.empty()) {
    planning::Reservations reserved(grid);
    for (const auto& v : scenario.vehicles) {
      const Cell start = planner.snap(v.start, fmt::format("fleet.vehicles.{}.start", v.id));
      planned.push_back({v.id, planner.plan(start, goal, &reserved)});
      if (planned.back().result.found) reserved.add_path(planned.back().result.cells);
    }
  } else {
    const Cell start = planner.snap(parse_point(from, dims, "--from"), "--from");
    planned.push_back({"path", planner.plan(start, goal)});
  }

  if (!out_dir.empty()) {
    std::vector<io::PlannedPathFigure> figure;
    for (const auto& p : planned)
      figure.push_back({p.id, p.result.found ? figure_points(grid, p.result.cells) : std::vector<std::array<double, 2>>{},
                        p.result.grid_length});
    io::write_plan_figure(out_dir, grid, figure,
                          fmt::format("{}: A* shortest paths on {} x {} cells", scenario.name.empty() ? "plan" : scenario.name,
                                      grid.cells()[0], grid.cells()[1]));
    std::cerr << "plan: wrote " << (std::filesystem::path(out_dir) / "plan.png").string() << " and .svg\n";
  }

  const auto path_json = [&](const planning::PlanResult& r) {
    nlohmann::json out;
    out["length"] = r.found ? nlohmann::json(r.grid_length) : nlohmann::json(nullptr);
    out["path"] = nlohmann::json::array();
    for (const Cell& c : r.cells) out["path"].push_back(point_json(grid.centre(c), dims));
    out["shortened_length"] = r.found ? nlohmann::json(r.shortened_length) : nlohmann::json(nullptr);
    out["waypoints"] = nlohmann::json::array();
    for (const Vec3& p : planning::flight_waypoints(grid, r.waypoints, scenario.domain.altitude))
      out["waypoints"].push_back({p[0], p[1], p[2]});
    out["expanded"] = r.expanded;
    return out;
  };
  if (json) {
    if (from.empty()) {
      nlohmann::json out{{"paths", nlohmann::json::array()}};
      for (const auto& p : planned) {
        nlohmann::json one = path_json(p.result);
        one["vehicle"] = p.id;
        one["overlap"] = p.result.overlap;
        out["paths"].push_back(std::move(one));
      }
      std::cout << out.dump() << "\n";
    } else {
      std::cout << path_json(planned.front().result).dump() << "\n";
    }
    return 0;
  }
  for (const auto& p : planned) {
    const planning::PlanResult& r = p.result;
    if (from.empty()) std::cout << p.id << ": ";
    if (!r.found) {
      std::cout << "no path: the goal cannot be reached from the start\n";
      continue;
    }
    std::cout << fmt::format("grid path: {} cells, length {:.6f}", r.cells.size(), r.grid_length);
    if (from.empty()) std::cout << fmt::format(", {} cells shared with the paths before it", r.overlap);
    std::cout << fmt::format("\nshortened: {} waypoints, length {:.6f}\n", r.waypoints.size(), r.shortened_length);
    for (const Vec3& w : planning::flight_waypoints(grid, r.waypoints, scenario.domain.altitude))
      std::cout << fmt::format("  {:.4f} {:.4f} {:.4f}\n", w[0], w[1], w[2]);
  }
  return 0;
}

int plan_movingai(const std::string& map_file, const std::string& scen_file, bool json) {
  const MovingAiMap map = read_movingai_map(map_file);
  const std::vector<ScenQuery> queries = read_movingai_scen(scen_file);
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const ScenQuery& q = queries[i];
    if (q.width != map.width || q.height != map.height)
      throw InputError(fmt::format("{}: query {}: map size {} x {} differs from {} ({} x {})", scen_file, i + 1, q.width,
                                   q.height, map_file, map.width, map.height));
    for (auto [x, y, what] : {std::tuple{q.start_x, q.start_y, "start"}, std::tuple{q.goal_x, q.goal_y, "goal"}}) {
      if (x < 0 || y < 0 || x >= map.width || y >= map.height)
        throw InputError(fmt::format("{}: query {}: {} ({}, {}) is outside the map", scen_file, i + 1, what, x, y));
      if (!map.free(x, y))
        throw InputError(fmt::format("{}: query {}: {} ({}, {}) is a blocked cell of {}", scen_file, i + 1, what, x, y, map_file));
    }
  }

  GridPlanner planner(planning::grid_from_movingai(map));
  std::vector<std::optional<double>> lengths(queries.size());
  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const ScenQuery& q = queries[i];
    lengths[i] = planner.path_length({q.start_x, q.start_y, 0}, {q.goal_x, q.goal_y, 0});
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // A mismatch differs from the file's optimal length by more than the file's precision allows (cli.md,
  // ruled 2026-12-16): half a unit in the last decimal written, plus 1e-9, plus 2e-8 of the length, which
  // admits the benchmark's own arithmetic (its lengths fall short of the exact a + b sqrt(2) by up to about
  // 1e-7 on long paths) and is still far below the gap between two octile lengths of different step counts.
  nlohmann::json lengths_json = nlohmann::json::array(), mismatches = nlohmann::json::array();
  double total = 0.0, worst = 0.0;
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const ScenQuery& q = queries[i];
    if (lengths[i]) {
      lengths_json.push_back(*lengths[i]);
      total += *lengths[i];
      worst = std::max(worst, std::abs(*lengths[i] - q.optimal_length));
    } else {
      lengths_json.push_back(nullptr);
    }
    if (!lengths[i] || std::abs(*lengths[i] - q.optimal_length) > q.rounding + 1e-9 + 2e-8 * q.optimal_length)
      mismatches.push_back({{"query", i}, {"expected", q.optimal_length},
                            {"planned", lengths[i] ? nlohmann::json(*lengths[i]) : nlohmann::json(nullptr)}});
  }
  if (json) {
    nlohmann::json out{{"queries", queries.size()}, {"lengths", lengths_json}, {"mismatches", mismatches},
                       {"total_length", total},     {"seconds", seconds},       {"max_difference", worst}};
    std::cout << out.dump() << "\n";
    return 0;
  }
  std::cout << fmt::format("{} queries on {} ({} x {}), {} mismatches, total length {:.6f}, largest difference {:.3g}\n",
                           queries.size(), map_file, map.width, map.height, mismatches.size(), total, worst);
  std::cout << fmt::format("planning time {:.6f} s ({:.2f} us per query)\n", seconds,
                           queries.empty() ? 0.0 : 1e6 * seconds / static_cast<double>(queries.size()));
  for (const auto& m : mismatches)
    std::cout << fmt::format("  mismatch: query {} planned {} expected {}\n", m["query"].get<std::size_t>(),
                             m["planned"].dump(), m["expected"].get<double>());
  return 0;
}

}  // namespace

void add_plan_command(CLI::App& root, int& exit_code) {
  auto* sub = root.add_subcommand("plan", "Plan a shortest grid path (A*, section III-B), or run a Moving AI benchmark");
  struct Options {
    std::string scenario, from, to, map, scen, out;
    bool json = false;
  };
  auto options = std::make_shared<Options>();
  sub->add_option("scenario", options->scenario, "Scenario file (with --from and --to)");
  sub->add_option("--from", options->from,
                  "Start point X,Y[,Z] in domain coordinates (without it: every vehicle of the fleet from its start, "
                  "the paper's Fig. 6)");
  sub->add_option("--to", options->to, "Goal point X,Y[,Z] in domain coordinates");
  sub->add_option("--map", options->map, "Moving AI .map file (with --scen)");
  sub->add_option("--scen", options->scen, "Moving AI .scen file (with --map)");
  sub->add_flag("--json", options->json, "Write one JSON document to stdout");
  sub->add_option("--out", options->out, "Folder for the figure of the paths (plan.png, plan.svg; 2-D scenarios)");
  sub->callback([options, &exit_code] {
    const Options& o = *options;
    const bool benchmark_mode = !o.map.empty() || !o.scen.empty();
    if (benchmark_mode) {
      if (o.map.empty()) throw InputError("--map: missing (the Moving AI mode needs --map FILE.map and --scen FILE.scen)");
      if (o.scen.empty()) throw InputError("--scen: missing (the Moving AI mode needs --map FILE.map and --scen FILE.scen)");
      if (!o.scenario.empty() || !o.from.empty() || !o.to.empty())
        throw InputError("--map/--scen: give either SCENARIO --from --to, or --map --scen, not both");
      if (!o.out.empty()) throw InputError("--out: the figure is drawn for a scenario's paths, not in the Moving AI mode");
      exit_code = plan_movingai(o.map, o.scen, o.json);
      return;
    }
    if (o.scenario.empty()) throw InputError("SCENARIO: missing (or use --map FILE.map --scen FILE.scen)");
    if (o.to.empty()) throw InputError("--to: missing (the goal point X,Y[,Z])");
    exit_code = plan_on_scenario(o.scenario, o.from, o.to, o.json, o.out);
  });
}

}  // namespace ef::app
