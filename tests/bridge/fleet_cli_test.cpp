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
#include "fleet_test_support.hpp"
#include "../server/http_client.hpp"
#include "bridge/dds.hpp"
#include "bridge/messages.hpp"
#include "bridge/topics.hpp"

using namespace ef;
namespace fs = std::filesystem;

namespace {

const std::string kSource = EVENTFLEET_SOURCE_DIR;



// The tests that compare a fleet with `run` give the UAVs 6 s (3 heartbeats of 2 s) before one counts as
// unreachable, so that a loaded machine (a parallel build, the sanitized suite) cannot take a live UAV out
// and change the mission.
std::string domain_env() {
  return "ROS_DOMAIN_ID=" + std::to_string(100 + ::getpid() % 100) + " EVENTFLEET_HEARTBEAT_PERIOD=2 ";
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
  const auto run = test::run_eventfleet("run " + sc + " --json --quiet --duration " + test::seconds(90, 40) + " --out " + (dir / "run").string());
  ASSERT_EQ(run.status, 0) << run.err;
  const auto fleet = test::run_command(domain_env() + EVENTFLEET_BINARY + " fleet " + sc +
                                       " --json --quiet --duration " + test::seconds(90, 40) + " --out " + (dir / "fleet").string());
  ASSERT_EQ(fleet.status, 0) << fleet.err;
  const auto a = nlohmann::json::parse(run.out), b = nlohmann::json::parse(fleet.out);
  EXPECT_GE(a["summary"]["generated"].get<int>(), 1);
  EXPECT_EQ(test::without_timings(a).dump(), test::without_timings(b).dump());
  const std::string ta = slurp(dir / "run" / "trajectory.csv"), tb = slurp(dir / "fleet" / "trajectory.csv");
  EXPECT_GT(ta.size(), 100000u);
  EXPECT_TRUE(ta == tb) << "trajectory.csv differs";
  fs::remove_all(dir);
}

TEST(FleetCli, AMissionAmongWallsIsTheSameOverDds) {
  const std::string sc = kSource + "/scenarios/fleet20-obstacles.yaml";
  const auto run = test::run_eventfleet("run " + sc + " --json --quiet --duration " + test::seconds(25, 10));
  ASSERT_EQ(run.status, 0) << run.err;
  const auto fleet = test::run_command(domain_env() + EVENTFLEET_BINARY + " fleet " + sc + " --json --quiet --duration " + test::seconds(25, 10));
  ASSERT_EQ(fleet.status, 0) << fleet.err;
  EXPECT_EQ(test::without_timings(nlohmann::json::parse(run.out)).dump(), test::without_timings(nlohmann::json::parse(fleet.out)).dump());
}

TEST(FleetCli, ThirtyTwoUavProcessesRunOnOneHost) {
  // 33 participants: past Cyclone's default MaxAutoParticipantIndex (9), which app/fleet.cpp raises.
  const std::string sc = kSource + "/tests/scenarios/fleet32.yaml";
  const auto run = test::run_eventfleet("run " + sc + " --json --quiet --duration " + test::seconds(8, 4));
  ASSERT_EQ(run.status, 0) << run.err;
  const auto fleet = test::run_command(domain_env() + EVENTFLEET_BINARY + " fleet " + sc + " --json --quiet --duration " + test::seconds(8, 4));
  ASSERT_EQ(fleet.status, 0) << fleet.err;
  const auto a = nlohmann::json::parse(run.out);
  EXPECT_EQ(a["fleet"].get<int>(), 32);
  EXPECT_EQ(test::without_timings(a).dump(), test::without_timings(nlohmann::json::parse(fleet.out)).dump());
}

TEST(FleetCli, FailuresAreHandledOverDdsAsInOneProcess) {
  // A link lost for 20 s and one for good, a dead rotor, a UAV that lands: commands over the wire.
  const std::string sc = kSource + "/tests/scenarios/faults/node-fleet-failures.yaml";
  const std::string duration = " --duration " + test::seconds(150, 90);
  const auto run = test::run_eventfleet("run " + sc + " --json --quiet" + duration);
  ASSERT_EQ(run.status, 0) << run.err;
  const auto fleet = test::run_command(domain_env() + EVENTFLEET_BINARY + " fleet " + sc + " --json --quiet" + duration);
  ASSERT_EQ(fleet.status, 0) << fleet.err;
  const auto a = nlohmann::json::parse(run.out);
  EXPECT_GE(a["summary"]["supervisor"]["landings"].get<int>(), 1) << a["summary"];
  EXPECT_GE(a["summary"]["supervisor"]["cuts"].get<int>(), 1) << a["summary"];
  EXPECT_EQ(test::without_timings(a).dump(), test::without_timings(nlohmann::json::parse(fleet.out)).dump());
}

TEST(FleetCli, APlainDdsReaderSeesThePosesAsRos2PoseStamped) {
  const std::string domain = std::to_string(100 + (::getpid() + 50) % 100);
  ::setenv("ROS_DOMAIN_ID", domain.c_str(), 1);
  ::setenv("EVENTFLEET_HEARTBEAT_PERIOD", "2", 1);
  // The same host-only configuration the fleet's processes take (app/fleet.cpp).
  test::keep_to_this_host();
  bridge::Participant participant(bridge::ros_domain_id());
  bridge::Reader<bridge::PoseStampedMsg> poses(participant, &geometry_msgs_msg_dds__PoseStamped__desc,
                                               bridge::pose_topic("uav1"), bridge::QosProfile::sensor_data);
  std::atomic<int> status{-1};
  std::string err;
  std::thread fleet([&] {
    const auto r = test::run_command(std::string(EVENTFLEET_BINARY) + " fleet " + kSource +
                                     "/scenarios/multi-uav.yaml --json --quiet --duration " + test::seconds(30, 25));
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

TEST(FleetCli, AKilledUavProcessLosesNoEventAndARestartedOneFliesAgain) {
  const std::string session = "kill_" + std::to_string(::getpid());
  const std::string env = "ROS_DOMAIN_ID=" + std::to_string(100 + (::getpid() + 25) % 100) +
                          " EVENTFLEET_SESSION=" + session + " ";
  const std::string sc = kSource + "/tests/scenarios/multi-uav-busy.yaml";
  const fs::path dir = fs::temp_directory_path() / ("eventfleet-kill-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  test::Result fleet;
  std::thread mission([&] {
    fleet = test::run_command(env + EVENTFLEET_BINARY + " fleet " + sc + " --json --quiet --out " + dir.string());
  });
  // ([-] keeps the shell that runs pgrep from matching its own command line.)
  const std::string which = "pgrep -f -- '[-]-id uav3 --session " + session + "$'";
  test::Result pid;
  for (int k = 0; k < 200 && pid.status != 0; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    pid = test::run_command(which);
  }
  std::this_thread::sleep_for(std::chrono::seconds(3));  // well into the mission
  ASSERT_EQ(pid.status, 0) << "no process of uav3 to kill";
  EXPECT_EQ(test::run_command("kill -9 " + pid.out).status, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  const auto again = test::run_command(env + EVENTFLEET_BINARY + " uav " + sc + " --id uav3 --session " + session);
  mission.join();
  ASSERT_EQ(fleet.status, 0) << fleet.err;
  EXPECT_EQ(again.status, 0) << again.err;
  EXPECT_NE(fleet.err.find("uav3 is unreachable"), std::string::npos) << fleet.err;
  EXPECT_NE(fleet.err.find("uav3 joined again"), std::string::npos) << fleet.err;
  const auto doc = nlohmann::json::parse(fleet.out);
  const auto& summary = doc["summary"];
  // No event lost: every one served (the stream gives the fleet time enough, as `run` serves them all).
  EXPECT_GE(summary["generated"].get<int>(), 5);
  EXPECT_EQ(summary["served"].get<int>(), summary["generated"].get<int>()) << summary;
  EXPECT_GE(summary["supervisor"]["landings"].get<int>(), 1) << summary;  // the lost UAV, to the Group System
  // The new process flew: its lock-step periods (of this mission, from its placing on).
  int flown = 0;
  EXPECT_EQ(std::sscanf(again.err.c_str(), "uav uav3: %d control periods flown", &flown), 1) << again.err;
  EXPECT_GT(flown, 1000) << again.err;
  fs::remove_all(dir);
}

TEST(FleetCli, AFastDdsReaderDecodesThePosesAsRos2PoseStamped) {
  // A second vendor (tests/bridge/fastdds/pose_reader.cpp: Debian's Fast DDS, its own CDR decoding).
  const std::string domain = std::to_string(100 + (::getpid() + 60) % 100);
  test::Result reader;
  std::thread read([&] {
    reader = test::run_command(std::string(EVENTFLEET_FASTDDS_READER) + " " + domain + " rt/uav1/pose 500 120");
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const auto fleet = test::run_command("ROS_DOMAIN_ID=" + domain + " EVENTFLEET_HEARTBEAT_PERIOD=2 " + EVENTFLEET_BINARY +
                                       " fleet " + kSource + "/scenarios/multi-uav.yaml --json --quiet --duration " +
                                       test::seconds(30, 10));
  read.join();
  EXPECT_EQ(fleet.status, 0) << fleet.err;
  EXPECT_EQ(reader.status, 0) << reader.out << reader.err;
  EXPECT_NE(reader.out.find("500 valid poses, 0 invalid"), std::string::npos) << reader.out;
}

TEST(FleetCli, UavsHoldThenLandWhenTheGroundFallsSilent) {
  const std::string session = "silent_" + std::to_string(::getpid());
  const std::string domain = std::to_string(100 + (::getpid() + 40) % 100);
  ::setenv("ROS_DOMAIN_ID", domain.c_str(), 1);
  test::keep_to_this_host();
  bridge::Participant participant(bridge::ros_domain_id());
  bridge::Reader<bridge::PoseStampedMsg> poses(participant, &geometry_msgs_msg_dds__PoseStamped__desc,
                                               bridge::pose_topic("uav1"), bridge::QosProfile::sensor_data);
  const fs::path err = fs::temp_directory_path() / ("eventfleet-silent-" + std::to_string(::getpid()) + ".err");
  std::thread mission([&] {
    test::run_command("sh -c 'EVENTFLEET_SESSION=" + session + " " + EVENTFLEET_BINARY +
                      " fleet " + kSource + "/tests/scenarios/multi-uav-busy.yaml --quiet > /dev/null 2>" + err.string() + "'");
  });
  const std::string uavs = "pgrep -f -- '[-]-session " + session + "$'";
  // (Anchored: the shells that run the fleet and pgrep hold the same words further on.)
  const std::string ground = "pgrep -f -- '^[^ ]*eventfleet fleet .*multi-uav-busy.yaml --quiet'";
  for (int k = 0; k < 200 && test::run_command(uavs).status != 0; ++k) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  int before = 0, after = 0;
  double last_z = 1.0;
  for (const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(3); std::chrono::steady_clock::now() < until;) {
    poses.wait(std::chrono::milliseconds(50));
    poses.take([&](const bridge::PoseStampedMsg&) { ++before; });
  }
  const auto pid = test::run_command(ground);
  ASSERT_EQ(pid.status, 0) << "no ground process to kill";
  ASSERT_EQ(test::run_command("kill -9 " + pid.out).status, 0);
  mission.join();
  // The UAV processes hold, land and end by themselves.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (test::run_command(uavs).status == 0 && std::chrono::steady_clock::now() < deadline) {
    poses.wait(std::chrono::milliseconds(100));
    poses.take([&](const bridge::PoseStampedMsg& m) {
      ++after;
      last_z = m.pose.position.z;
    });
  }
  EXPECT_NE(test::run_command(uavs).status, 0) << "UAV processes still running 60 s after the ground died";
  const std::string log = slurp(err);
  fs::remove(err);
  EXPECT_GT(before, 100);
  EXPECT_GT(after, 100) << "no poses while holding and landing";
  EXPECT_LT(last_z, 0.1) << "uav1 did not land";
  EXPECT_NE(log.find("uav1: nothing from the ground for"), std::string::npos) << log;
  EXPECT_NE(log.find("holding"), std::string::npos) << log;
  EXPECT_NE(log.find("landing"), std::string::npos) << log;
  EXPECT_NE(log.find("uav1: the ground fell silent; held, then landed"), std::string::npos) << log;
}

TEST(FleetCli, TheGroundStationServesAFleetOfProcesses) {
  // `eventfleet ground SCENARIO --port P`: the ground station's API on a fleet of UAV processes started by
  // hand; an event posted to it is served by the processes, reset is refused, SIGINT ends them all.
  const std::string session = "station_" + std::to_string(::getpid());
  const int port = 20000 + ::getpid() % 20000;
  const std::string env = "ROS_DOMAIN_ID=" + std::to_string(100 + (::getpid() + 10) % 100) + " EVENTFLEET_SESSION=" + session +
                          " EVENTFLEET_HEARTBEAT_PERIOD=2 ";
  const std::string sc = kSource + "/scenarios/multi-uav.yaml";
  test::Result ground;
  std::thread station([&] {
    ground = test::run_command(env + EVENTFLEET_BINARY + " ground " + sc + " --port " + std::to_string(port) + " --speed 0");
  });
  std::string uavs;
  for (int k = 1; k <= 8; ++k)
    uavs += env + EVENTFLEET_BINARY + " uav " + sc + " --id uav" + std::to_string(k) + " --session " + session + " & ";
  ASSERT_EQ(test::run_command("sh -c '" + uavs + "wait' > /dev/null 2>&1 &").status, 0);
  const auto state = [&] {
    const auto r = server::test::request(port, "GET", "/api/state");
    return r.status == 200 ? nlohmann::json::parse(r.body, nullptr, false) : nlohmann::json();
  };
  nlohmann::json s;
  for (int k = 0; k < 600 && !(s.is_object() && s["time"].get<double>() > 1.0); ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    s = state();
  }
  ASSERT_TRUE(s.is_object()) << "no ground station on port " << port;
  const auto posted = server::test::request(port, "POST", "/api/events", R"({"position": [10, 10], "uavs": 2})");
  EXPECT_EQ(posted.status, 201) << posted.body;
  bool served = false;
  for (int k = 0; k < 1200 && !served; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    s = state();
    if (s.is_object())
      for (const auto& e : s["events"])
        if (e["source"] == "external" && e["served"].get<bool>()) served = true;
  }
  EXPECT_TRUE(served) << s.dump();
  const auto reset = server::test::request(port, "POST", "/api/control", R"({"action": "reset"})");
  EXPECT_EQ(reset.status, 409) << reset.body;
  test::run_command("pkill -INT -f -- '^[^ ]*eventfleet ground .*--port " + std::to_string(port) + "'");
  station.join();
  EXPECT_EQ(ground.status, 0) << ground.err;
  const std::string left = "pgrep -f -- '[-]-session " + session + "$'";
  for (int k = 0; k < 300 && test::run_command(left).status == 0; ++k) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_NE(test::run_command(left).status, 0) << "UAV processes still running after the ground ended";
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
