// End to end: the real `eventfleet plan` binary, both forms (cli.md). Lengths are checked against the
// Moving AI file and against the test's own Dijkstra on the scenario's grid; bad input exits 2.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/movingai.hpp"
#include "scenario/load_scenario.hpp"
#include "reference.hpp"

namespace ef::planning {
namespace {

namespace fs = std::filesystem;

struct CliRun {
  int status = -1;
  std::string out;
};

CliRun run(const std::string& args) {
  const std::string command = std::string(EVENTFLEET_BINARY) + " " + args + " 2>/dev/null";
  CliRun r;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buffer{};
  std::size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) r.out.append(buffer.data(), n);
  const int status = pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

const fs::path kData = fs::path(EVENTFLEET_SHARED_DATA) / "movingai";
const fs::path kFig6 = fs::path(EVENTFLEET_SOURCE_DIR) / "scenarios" / "paper-fig6.yaml";

TEST(PlanCli, MovingAiModeReportsEveryQuery) {
  const fs::path map = kData / "maps/dao/arena.map", scen = kData / "scen/dao/arena.map.scen";
  if (!fs::exists(map) || !fs::exists(scen)) GTEST_SKIP() << "Moving AI data not found under " << kData;
  const CliRun r = run("plan --map " + map.string() + " --scen " + scen.string() + " --json");
  ASSERT_EQ(r.status, 0);
  const auto doc = nlohmann::json::parse(r.out);
  const auto queries = read_movingai_scen(scen);
  ASSERT_EQ(doc.at("queries").get<std::size_t>(), queries.size());
  ASSERT_EQ(doc.at("lengths").size(), queries.size());
  double total = 0;
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const double length = doc["lengths"][i].get<double>();
    EXPECT_NEAR(length, queries[i].optimal_length, queries[i].rounding + 1e-9) << "query " << i;
    total += length;
  }
  EXPECT_TRUE(doc.at("mismatches").empty());
  EXPECT_NEAR(doc.at("total_length").get<double>(), total, 1e-9 * total);
  EXPECT_GE(doc.at("seconds").get<double>(), 0.0);
}

// The normative rule of cli.md (ruled 2026-12-16) on every shared benchmark file: `mismatches` is empty.
// Release builds run every file (14 449 queries); Debug and sanitizer builds, about 20 times slower, the
// smallest one.
TEST(PlanCli, MismatchesAreEmptyOnEveryBenchmarkFile) {
  if (!fs::is_directory(kData / "maps")) GTEST_SKIP() << "Moving AI data not found under " << kData;
  std::vector<std::pair<fs::path, fs::path>> files;
  for (const auto& set : fs::directory_iterator(kData / "maps"))
    for (const auto& map : fs::directory_iterator(set.path())) {
      const fs::path scen = kData / "scen" / set.path().filename() / (map.path().filename().string() + ".scen");
      if (fs::exists(scen)) files.emplace_back(map.path(), scen);
    }
  for (const auto& entry : fs::directory_iterator(kData / "mapf"))
    if (entry.path().extension() == ".scen") files.emplace_back(kData / "mapf" / "random-32-32-20.map", entry.path());
  std::sort(files.begin(), files.end());
#ifndef NDEBUG
  files.erase(std::remove_if(files.begin(), files.end(),
                             [](const auto& f) { return f.second.filename() != "arena.map.scen"; }),
              files.end());
#endif
  ASSERT_FALSE(files.empty());
  std::size_t queries = 0;
  for (const auto& [map, scen] : files) {
    const CliRun r = run("plan --map " + map.string() + " --scen " + scen.string() + " --json");
    ASSERT_EQ(r.status, 0) << scen;
    const auto doc = nlohmann::json::parse(r.out);
    EXPECT_TRUE(doc.at("mismatches").empty()) << scen << ": " << doc.at("mismatches").dump();
    EXPECT_FALSE(doc.contains("beyond_file_precision")) << "one key, one meaning";
    queries += doc.at("queries").get<std::size_t>();
  }
#ifdef NDEBUG
  EXPECT_EQ(queries, 14449u) << "every query of the shared files";
#endif
}

TEST(PlanCli, MovingAiModeBadInputExitsTwo) {
  const fs::path map = kData / "maps/dao/arena.map", other = kData / "scen/dao/den312d.map.scen";
  if (!fs::exists(map) || !fs::exists(other)) GTEST_SKIP() << "Moving AI data not found under " << kData;
  EXPECT_EQ(run("plan --map " + map.string() + " --scen " + other.string()).status, 2);  // size mismatch
  EXPECT_EQ(run("plan --map " + map.string()).status, 2);
  EXPECT_EQ(run("plan --map /nonexistent.map --scen " + other.string()).status, 2);
}

TEST(PlanCli, ScenarioModeMatchesDijkstra) {
  const Scenario scenario = load_scenario(kFig6);
  const Grid& grid = scenario.grid;
  const std::array<int, 3> from{1, 3, 0}, to{80, 90, 0};  // cells of the points below (1 m cells)
  const CliRun r = run("plan " + kFig6.string() + " --from 1.2,3.7 --to 80.5,90.1 --json");
  ASSERT_EQ(r.status, 0);
  const auto doc = nlohmann::json::parse(r.out);
  const double expected = test::dijkstra(grid, from)[grid.index(to[0], to[1])];
  EXPECT_NEAR(doc.at("length").get<double>(), expected, 1e-9 * expected);
  const auto& path = doc.at("path");
  ASSERT_GE(path.size(), 2u);
  EXPECT_EQ(path.front(), nlohmann::json({1.5, 3.5}));
  EXPECT_EQ(path.back(), nlohmann::json({80.5, 90.5}));
  double length = 0;
  for (std::size_t i = 1; i < path.size(); ++i)
    length += std::hypot(path[i][0].get<double>() - path[i - 1][0].get<double>(),
                         path[i][1].get<double>() - path[i - 1][1].get<double>());
  EXPECT_NEAR(length, expected, 1e-9 * expected);
  EXPECT_LE(doc.at("shortened_length").get<double>(), expected + 1e-9);
}

TEST(PlanCli, ScenarioModeBadInputExitsTwo) {
  const std::string fig6 = kFig6.string();
  EXPECT_EQ(run("plan " + fig6 + " --from 1,3 --to 101,5").status, 2);       // outside the domain
  EXPECT_EQ(run("plan " + fig6 + " --from 1,3 --to 25,30").status, 2);       // in an obstacle
  EXPECT_EQ(run("plan " + fig6 + " --from 1,3,1 --to 5,5").status, 2);       // 3 numbers for 2-D
  EXPECT_EQ(run("plan " + fig6 + " --from 1,nan --to 5,5").status, 2);
  EXPECT_EQ(run("plan " + fig6 + " --from 5,5").status, 2);                 // no goal
  EXPECT_EQ(run("plan /nonexistent.yaml --from 1,1 --to 2,2").status, 2);
  EXPECT_EQ(run("plan " + fig6 + " --from 1,3 --to 5,5").status, 0);
}

// Cells of a JSON path of cell centres (1 m cells from 0).
std::vector<std::array<int, 2>> path_cells(const nlohmann::json& path) {
  std::vector<std::array<int, 2>> cells;
  for (const auto& p : path) cells.push_back({static_cast<int>(std::floor(p[0].get<double>())), static_cast<int>(std::floor(p[1].get<double>()))});
  return cells;
}

std::size_t shared_cells(const std::vector<std::array<int, 2>>& a, const std::vector<std::vector<std::array<int, 2>>>& others) {
  std::size_t n = 0;
  for (std::size_t k = 1; k < a.size(); ++k)
    for (const auto& o : others) n += static_cast<std::size_t>(std::count(o.begin(), o.end(), a[k]));
  return n;
}

// The paper's Fig. 6: without --from, every vehicle from its start to the goal, each on a shortest path
// (the test's own Dijkstra), and among shortest paths the ones planned later overlap the earlier ones
// no more than their plain shortest paths do (ERRATA note 10: a tie-break, never longer).
TEST(PlanCli, FleetFormIsFig6) {
  const Scenario scenario = load_scenario(kFig6);
  const Grid& grid = scenario.grid;
  const fs::path out = fs::temp_directory_path() / "eventfleet-plan-fig6";
  fs::remove_all(out);
  const CliRun r = run("plan " + kFig6.string() + " --to 80.5,90.1 --json --out " + out.string());
  ASSERT_EQ(r.status, 0);
  const auto doc = nlohmann::json::parse(r.out);
  const auto& paths = doc.at("paths");
  ASSERT_EQ(paths.size(), scenario.vehicles.size());
  std::vector<std::vector<std::array<int, 2>>> before;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    const auto& v = scenario.vehicles[i];
    EXPECT_EQ(paths[i].at("vehicle"), v.id);
    const std::array<int, 3> start{static_cast<int>(std::floor(v.start[0])), static_cast<int>(std::floor(v.start[1])), 0};
    const double expected = test::dijkstra(grid, start)[grid.index(80, 90)];
    EXPECT_NEAR(paths[i].at("length").get<double>(), expected, 1e-9 * expected) << v.id;
    const auto cells = path_cells(paths[i].at("path"));
    ASSERT_FALSE(cells.empty());
    EXPECT_EQ(cells.front(), (std::array<int, 2>{start[0], start[1]}));
    EXPECT_EQ(cells.back(), (std::array<int, 2>{80, 90}));
    EXPECT_EQ(paths[i].at("overlap").get<std::size_t>(), shared_cells(cells, before)) << v.id;
    // The same vehicle's plain shortest path (no tie-break) overlaps the earlier paths at least as much.
    const CliRun plain = run("plan " + kFig6.string() + " --from " + std::to_string(v.start[0]) + "," + std::to_string(v.start[1]) +
                             " --to 80.5,90.1 --json");
    ASSERT_EQ(plain.status, 0);
    const auto plain_doc = nlohmann::json::parse(plain.out);
    EXPECT_NEAR(plain_doc.at("length").get<double>(), expected, 1e-9 * expected);
    EXPECT_LE(shared_cells(cells, before), shared_cells(path_cells(plain_doc.at("path")), before)) << v.id;
    before.push_back(cells);
  }
  // The figure: PNG (by its signature) and SVG, no temporary files left.
  for (const char* name : {"plan.png", "plan.svg"}) EXPECT_GT(fs::file_size(out / name), 1000u) << name;
  std::FILE* png = std::fopen((out / "plan.png").c_str(), "rb");
  ASSERT_NE(png, nullptr);
  unsigned char signature[8] = {};
  EXPECT_EQ(std::fread(signature, 1, 8, png), 8u);
  std::fclose(png);
  EXPECT_EQ(signature[1], 'P');
  EXPECT_EQ(signature[2], 'N');
  EXPECT_EQ(signature[3], 'G');
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(out)) ++files;
  EXPECT_EQ(files, 2u);
  fs::remove_all(out);
  // --out belongs to the scenario forms.
  const fs::path map = kData / "maps/dao/arena.map", scen = kData / "scen/dao/arena.map.scen";
  EXPECT_EQ(run("plan --map " + map.string() + " --scen " + scen.string() + " --out " + out.string()).status, 2);
}

TEST(PlanCli, UnreachableGoalIsAnOrdinaryResult) {
  // The enclosed pocket of a temporary scenario: a ring of obstacles around (8, 8).
  const fs::path file = fs::temp_directory_path() / "eventfleet-plan-pocket.yaml";
  {
    std::FILE* f = std::fopen(file.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("version: 1\ndomain:\n  bounds: [[0, 10], [0, 10]]\n  cells: [10, 10]\n  obstacles:\n"
               "    - {min: [6, 6], max: [10, 6.5]}\n    - {min: [6, 6], max: [6.5, 10]}\n"
               "demand:\n  - {uavs: 1, rate: 1.0, density: uniform}\nfleet:\n  vehicles:\n"
               "    - {id: uav1, start: [1, 1]}\n",
               f);
    std::fclose(f);
  }
  const CliRun r = run("plan " + file.string() + " --from 1,1 --to 8.5,8.5 --json");
  fs::remove(file);
  ASSERT_EQ(r.status, 0);
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_TRUE(doc.at("length").is_null());
  EXPECT_TRUE(doc.at("path").empty());
}

}  // namespace
}  // namespace ef::planning
