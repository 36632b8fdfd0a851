// `eventfleet fleet` (cli.md, normative): one process per UAV over DDS flies the mission of `run`. In
// lock-step on the simulated clock the two --json documents are the same to the last digit (timing keys
// aside), and so are the trajectories `--out` writes. A plain DDS reader in this test sees rt/<id>/pose as
// geometry_msgs::msg::dds_::PoseStamped_. Each test runs on a DDS domain of its own (ROS_DOMAIN_ID from the
// process id), so that suites running in parallel keep apart.
#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "../cli/run_binary.hpp"
#include "bridge/dds.hpp"
#include "bridge/messages.hpp"
#include "bridge/topics.hpp"

using namespace ef;
namespace fs = std::filesystem;

namespace {

const std::string kSource = EVENTFLEET_SOURCE_DIR;

std::string domain_env() { return "ROS_DOMAIN_ID=" + std::to_string(100 + ::getpid() % 100) + " "; }

// The document without the keys that time the run (they differ from run to run of the same mission).
nlohmann::json without_timings(nlohmann::json j) {
  if (j.is_object()) {
    for (const char* key : {"seconds", "real_time_factor", "wall_seconds"}) j.erase(key);
    for (auto& [key, value] : j.items()) value = without_timings(value);
  } else if (j.is_array()) {
    for (auto& value : j) value = without_timings(value);
  }
  return j;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(FleetCli, ProcessesOnDdsFlyTheMissionOfRunToTheLastDigit) {
  const fs::path dir = fs::temp_directory_path() / ("eventfleet-fleet-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string sc = kSource + "/scenarios/multi-uav.yaml";
  const auto run = test::run_eventfleet("run " + sc + " --json --quiet --duration 90 --out " + (dir / "run").string());
  ASSERT_EQ(run.status, 0) << run.err;
  const auto fleet = test::run_command(domain_env() + EVENTFLEET_BINARY + " fleet " + sc +
                                       " --json --quiet --duration 90 --out " + (dir / "fleet").string());
  ASSERT_EQ(fleet.status, 0) << fleet.err;
  const auto a = nlohmann::json::parse(run.out), b = nlohmann::json::parse(fleet.out);
  EXPECT_GE(a["summary"]["generated"].get<int>(), 1);
  EXPECT_EQ(without_timings(a).dump(), without_timings(b).dump());
  const std::string ta = slurp(dir / "run" / "trajectory.csv"), tb = slurp(dir / "fleet" / "trajectory.csv");
  EXPECT_GT(ta.size(), 100000u);
  EXPECT_TRUE(ta == tb) << "trajectory.csv differs";
  fs::remove_all(dir);
}

TEST(FleetCli, AMissionAmongWallsIsTheSameOverDds) {
  const std::string sc = kSource + "/scenarios/fleet20-obstacles.yaml";
  const auto run = test::run_eventfleet("run " + sc + " --json --quiet --duration 25");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto fleet = test::run_command(domain_env() + EVENTFLEET_BINARY + " fleet " + sc + " --json --quiet --duration 25");
  ASSERT_EQ(fleet.status, 0) << fleet.err;
  EXPECT_EQ(without_timings(nlohmann::json::parse(run.out)).dump(), without_timings(nlohmann::json::parse(fleet.out)).dump());
}

TEST(FleetCli, FailuresAreHandledOverDdsAsInOneProcess) {
  // A link lost for 20 s and one for good, a dead rotor, a UAV that lands: commands over the wire.
  const std::string sc = kSource + "/tests/scenarios/faults/node-fleet-failures.yaml";
  const auto run = test::run_eventfleet("run " + sc + " --json --quiet");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto fleet = test::run_command(domain_env() + EVENTFLEET_BINARY + " fleet " + sc + " --json --quiet");
  ASSERT_EQ(fleet.status, 0) << fleet.err;
  const auto a = nlohmann::json::parse(run.out);
  EXPECT_GE(a["summary"]["supervisor"]["landings"].get<int>(), 1) << a["summary"];
  EXPECT_GE(a["summary"]["supervisor"]["cuts"].get<int>(), 1) << a["summary"];
  EXPECT_EQ(without_timings(a).dump(), without_timings(nlohmann::json::parse(fleet.out)).dump());
}

TEST(FleetCli, APlainDdsReaderSeesThePosesAsRos2PoseStamped) {
  const std::string domain = std::to_string(100 + (::getpid() + 50) % 100);
  ::setenv("ROS_DOMAIN_ID", domain.c_str(), 1);
  // The same host-only configuration the fleet's processes take (app/fleet.cpp).
  ::setenv("CYCLONEDDS_URI",
           "<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
           "<AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex>"
           "<MaxAutoParticipantIndex>200</MaxAutoParticipantIndex><Peers><Peer address=\"127.0.0.1\"/></Peers>"
           "</Discovery></Domain></CycloneDDS>",
           1);
  bridge::Participant participant(bridge::ros_domain_id());
  bridge::Reader<bridge::PoseStampedMsg> poses(participant, &geometry_msgs_msg_dds__PoseStamped__desc,
                                               bridge::pose_topic("uav1"), bridge::QosProfile::sensor_data);
  std::atomic<int> status{-1};
  std::string err;
  std::thread fleet([&] {
    const auto r = test::run_command(std::string(EVENTFLEET_BINARY) + " fleet " + kSource +
                                     "/scenarios/multi-uav.yaml --json --quiet --duration 30");
    err = r.err;
    status = r.status;
  });
  int seen = 0, bad = 0;
  double last = -1.0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (status.load() < 0 && std::chrono::steady_clock::now() < deadline) {
    poses.wait(std::chrono::milliseconds(200));
    poses.take([&](const bridge::PoseStampedMsg& m) {
      ++seen;
      const double t = m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec;
      const auto& q = m.pose.orientation;
      const double norm = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
      if (std::string(m.header.frame_id) != "world" || t <= last || std::abs(norm - 1.0) > 1e-9 ||
          m.pose.position.x < 0.0 || m.pose.position.x > 20.0 || std::abs(m.pose.position.z - 1.0) > 0.2)
        ++bad;
      last = t;
    });
  }
  fleet.join();
  ASSERT_EQ(status.load(), 0) << err;
  // Best effort on loopback loses almost nothing: 3000 poses in 30 s, once a control period.
  EXPECT_GT(seen, 1000);
  EXPECT_EQ(bad, 0);
  EXPECT_GT(last, 20.0);
}

TEST(FleetCli, BadInputIsRefusedWithExitCode2) {
  const std::string sc = kSource + "/scenarios/multi-uav.yaml";
  auto r = test::run_eventfleet("uav " + sc + " --id nosuch");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--id: no vehicle 'nosuch'"), std::string::npos) << r.err;
  r = test::run_command("ROS_DOMAIN_ID=abc " + std::string(EVENTFLEET_BINARY) + " fleet " + sc + " --quiet");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("ROS_DOMAIN_ID: 'abc'"), std::string::npos) << r.err;
  r = test::run_eventfleet("fleet " + kSource + "/no/such.yaml --quiet");
  EXPECT_EQ(r.status, 2);
  r = test::run_eventfleet("fleet " + sc + " --policy nosuch");
  EXPECT_EQ(r.status, 2);
}
