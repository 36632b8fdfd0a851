// End-to-end: the real `eventfleet coverage` on real scenario files, its JSON contract (cli.md) and
// an independent recomputation of the reported cost from the reported positions.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <sys/wait.h>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "scenario/load_scenario.hpp"
#include "group/coverage/coverage_cost.hpp"
#include "group/coverage/coverage_problem.hpp"

namespace {

struct CliRun {
  int status;
  std::string out;
};

CliRun run(const std::string& args) {
  const std::string cmd = std::string(EVENTFLEET_BINARY) + " " + args + " 2>/dev/null";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  std::size_t got;
  while ((got = fread(buf.data(), 1, buf.size(), pipe)) > 0) out.append(buf.data(), got);
  const int status = pclose(pipe);
  return {WEXITSTATUS(status), out};
}

const std::string kFig3 = std::string(EVENTFLEET_SOURCE_DIR) + "/scenarios/paper-fig3.yaml";

}  // namespace

TEST(CoverageCli, JsonContractAndIndependentCost) {
  const CliRun r = run("coverage " + kFig3 + " --json");
  ASSERT_EQ(r.status, 0);
  const auto doc = nlohmann::json::parse(r.out);  // exactly one document: parse fails on trailing text
  for (const char* key : {"positions", "cost", "iterations", "cost_history", "converged"}) EXPECT_TRUE(doc.contains(key)) << key;
  const auto history = doc["cost_history"].get<std::vector<double>>();
  ASSERT_FALSE(history.empty());
  for (std::size_t k = 1; k < history.size(); ++k) EXPECT_LE(history[k], history[k - 1]);
  EXPECT_EQ(static_cast<int>(history.size()), doc["iterations"].get<int>() + 1);
  // Recompute J by the normative discretisation, brute force, from the reported positions.
  const ef::Scenario sc = ef::load_scenario(kFig3);
  const auto problem = ef::coverage::make_coverage_problem(sc);
  std::vector<ef::Vec3> p;
  for (const auto& q : doc["positions"]) p.emplace_back(q[0].get<double>(), q[1].get<double>(), 0.0);
  ASSERT_EQ(p.size(), sc.vehicles.size());
  const double cost = doc["cost"].get<double>();
  EXPECT_NEAR(ef::coverage::evaluate_coverage_reference(problem, p).cost, cost, 1e-9 * cost);
  EXPECT_DOUBLE_EQ(history.back(), cost);
}

TEST(CoverageCli, BuiltInScenarioIsTheFig3File) {
  const CliRun a = run("coverage --json");
  const CliRun b = run("coverage " + kFig3 + " --json");
  ASSERT_EQ(a.status, 0);
  EXPECT_EQ(a.out, b.out);
}

TEST(CoverageCli, OutWritesPngAndSvg) {
  const auto dir = std::filesystem::temp_directory_path() / "ef_coverage_cli_out";
  std::filesystem::remove_all(dir);
  const CliRun r = run("coverage " + kFig3 + " --max-iterations 5 --starts 1 --out " + dir.string());
  ASSERT_EQ(r.status, 0);
  EXPECT_GT(std::filesystem::file_size(dir / "coverage.png"), 1000u);
  EXPECT_GT(std::filesystem::file_size(dir / "coverage.svg"), 1000u);
  std::filesystem::remove_all(dir);
}

TEST(CoverageCli, BadInputExitsTwo) {
  EXPECT_EQ(run("coverage /nonexistent/file.yaml --json").status, 2);
  EXPECT_EQ(run("coverage " + kFig3 + " --tolerance -1").status, 2);
  EXPECT_EQ(run("coverage " + kFig3 + " --starts 0").status, 2);
  EXPECT_EQ(run("coverage " + kFig3 + " --max-iterations x").status, 2);
}

// The kernel's threads change no result: one, two, three and the default (one per hardware thread) give
// the same document, on a grid large enough (400 x 400) for the kernel to start more than one.
TEST(CoverageCli, ThreadsChangeNoResult) {
  const auto file = std::filesystem::temp_directory_path() / "ef_coverage_cli_threads.yaml";
  {
    std::ofstream out(file);
    out << "version: 1\nseed: 3\ndomain: {bounds: [[0, 8], [0, 8]], cells: [400, 400]}\n"
           "demand:\n  - {uavs: 1, rate: 0.02, density: uniform}\n"
           "  - {uavs: 2, rate: 0.01, density: {gaussians: [{mean: [5, 3], sigma: [1.5, 1.5], weight: 1}]}}\n"
           "cost: {kind: travel_time}\nfleet: {count: 12}\n";
  }
  const std::string base = "coverage " + file.string() + " --json --starts 1 --max-iterations 8";
  const CliRun a = run(base);
  ASSERT_EQ(a.status, 0);
  for (const char* t : {" --threads 1", " --threads 2", " --threads 3"}) EXPECT_EQ(run(base + t).out, a.out) << t;
  EXPECT_EQ(run(base + " --threads -1").status, 2);
  std::filesystem::remove(file);
}
