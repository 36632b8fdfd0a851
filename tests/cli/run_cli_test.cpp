// End to end: the real `eventfleet run` on the scenario files (cli.md): the built-in Fig. 8 equals its
// scenario file and is byte-identical run to run, the summary's invariants hold on every scenario and
// policy, --out writes the figures and tables, --threads changes no byte of the document or the
// trajectory, and bad input exits 2.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <sys/wait.h>

#include <nlohmann/json.hpp>

namespace {

std::string run_command(const std::string& args, int& status) {
  const std::string cmd = std::string(EVENTFLEET_BINARY) + " run " + args + " 2>/dev/null";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  std::string out;
  std::array<char, 4096> buf{};
  while (std::size_t n = fread(buf.data(), 1, buf.size(), pipe.get())) out.append(buf.data(), n);
  status = pclose(pipe.release());
  return out;
}

}  // namespace

TEST(RunCommand, BuiltInFig8EqualsTheScenarioFileAndIsDeterministic) {
  int status = 0;
  // --out keeps the built-in run from writing its default folder into the working directory.
  const auto dir = std::filesystem::temp_directory_path() / "eventfleet_run_builtin";
  const auto builtin = run_command("--json --quiet --out " + dir.string(), status);
  std::filesystem::remove_all(dir);
  ASSERT_EQ(status, 0);
  const auto file = run_command(std::string(EVENTFLEET_SOURCE_DIR) + "/scenarios/paper-fig8.yaml --json --quiet", status);
  ASSERT_EQ(status, 0);
  EXPECT_EQ(builtin, file);
  const auto again = run_command(std::string(EVENTFLEET_SOURCE_DIR) + "/scenarios/paper-fig8.yaml --json --quiet", status);
  EXPECT_EQ(file, again);  // same file and seed: byte-identical
  const auto doc = nlohmann::json::parse(file);
  EXPECT_EQ(doc["summary"]["generated"], 2);
  EXPECT_EQ(doc["summary"]["served"], 2);
}

TEST(RunCommand, SummaryInvariantsOnEveryScenarioFile) {
  for (const char* name : {"paper-fig8", "multi-uav", "fleet20-obstacles"}) {
    for (const char* policy : {"paper", "lloyd", "static"}) {
      int status = 0;
      const auto out = run_command(std::string(EVENTFLEET_SOURCE_DIR) + "/scenarios/" + name +
                                       ".yaml --json --quiet --duration 40 --policy " + policy,
                                   status);
      ASSERT_EQ(status, 0) << name;
      const auto doc = nlohmann::json::parse(out);
      const auto& s = doc["summary"];
      EXPECT_EQ(s["generated"].get<int>(), s["served"].get<int>() + s["unserved"].get<int>()) << name << " " << policy;
      EXPECT_EQ(doc["events"].size(), s["generated"].get<std::size_t>());
      EXPECT_EQ(s["separation_violations"].get<int>(), 0) << name << " " << policy;
      for (const auto& e : doc["events"]) {
        EXPECT_EQ(e["served"].get<bool>(), !e["waiting_time"].is_null());
        if (e["served"].get<bool>()) {
          EXPECT_EQ(e["vehicles"].size(), e["uavs"].get<std::size_t>());
        }
      }
    }
  }
}

TEST(RunCommand, WritesTheFiguresAndTables) {
  const auto dir = std::filesystem::temp_directory_path() / "eventfleet_run_test";
  std::filesystem::remove_all(dir);
  int status = 0;
  run_command("--quiet --out " + dir.string(), status);
  ASSERT_EQ(status, 0);
  for (const char* f : {"summary.json", "trajectory.csv", "events.csv", "fig8.png", "fig8.svg",
                        "waiting_time_histogram.png", "waiting_time_histogram.svg", "snapshot_01.png"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  std::ifstream csv(dir / "trajectory.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "t,id,x,y,z");
  std::filesystem::remove_all(dir);
}

// 32 UAVs with every kind of fault, their flight stacks and followers on 1, 2 and 3 threads: the same
// document and the same trajectory.csv, byte for byte (sim/local_fleet.hpp).
TEST(RunCommand, AnyThreadCountWritesTheSameBytes) {
  const std::string scenario = std::string(EVENTFLEET_SOURCE_DIR) + "/tests/scenarios/faults/fleet32-faults.yaml";
  const auto read = [](const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  std::string document, trajectory;
  for (const int threads : {1, 2, 3}) {
    const auto dir = std::filesystem::temp_directory_path() / ("eventfleet_run_threads_" + std::to_string(threads));
    std::filesystem::remove_all(dir);
    int status = 0;
    const auto out = run_command(scenario + " --json --quiet --threads " + std::to_string(threads) + " --out " + dir.string(), status);
    ASSERT_EQ(status, 0);
    const auto csv = read(dir / "trajectory.csv");
    std::filesystem::remove_all(dir);
    ASSERT_GT(csv.size(), 100000u);  // 32 UAVs at 50 Hz for 20 s
    if (threads == 1) {
      document = out;
      trajectory = csv;
      continue;
    }
    EXPECT_EQ(out, document) << threads << " threads";
    EXPECT_TRUE(csv == trajectory) << threads << " threads: trajectory.csv differs";
  }
}

TEST(RunCommand, BadInputExitsTwo) {
  int status = 0;
  run_command("/nonexistent/scenario.yaml", status);
  EXPECT_EQ(WEXITSTATUS(status), 2);
  run_command("--policy nonsense", status);
  EXPECT_EQ(WEXITSTATUS(status), 2);
  run_command("--threads -1", status);
  EXPECT_EQ(WEXITSTATUS(status), 2);
}

// An --out folder that cannot be made is bad input: exit 2 with the reason, before any simulation,
// and nothing on stdout.
TEST(RunCommand, UncreatableOutFolderExitsTwoBeforeRunning) {
  const auto file = std::filesystem::temp_directory_path() / "eventfleet_run_not_a_folder";
  std::ofstream(file) << "x";
  int status = 0;
  const auto out = run_command("--quiet --json --out " + (file / "sub").string(), status);
  std::filesystem::remove(file);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_TRUE(out.empty()) << out;
}
