// `--backend crazyswarm2` (docs/fleet.md): the UAV processes fly Crazyflies behind Crazyswarm2's server.
// Checked against Crazyswarm2's own message definitions (crazyflie_interfaces/FullState: header, pose,
// twist, acc) and its crazyflies.yaml layout, and end to end against a stand-in for the server with
// simulated Crazyflies (tests/bridge/crazyswarm2/stand_in.cpp): the mission on wall time serves its
// events, the set-points reach the Crazyflies, the trajectories are theirs, and they are landed at the end.
#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "../cli/run_binary.hpp"
#include "bridge/full_state.hpp"
#include "core/error.hpp"
#include "fleet_test_support.hpp"
#include "scenario/crazyflies_file.hpp"
#include "scenario/load_scenario.hpp"

using namespace ef;
namespace fs = std::filesystem;

namespace {

const char* const kScenario = R"(version: 1
name: crazyswarm2-pair
seed: 2
domain:
  bounds: [[0, 5], [0, 5]]
  cells: [50, 50]
  altitude: 1.0
demand:
  - {uavs: 1, rate: 0.02, density: uniform}
  - {uavs: 2, rate: 0.01, density: uniform}
fleet:
  vehicles:
    - {id: uav1, start: [1, 1]}
    - {id: uav2, start: [2, 1]}
vehicle:
  separation: 0.5
  max_speed: 1.0
events:
  scripted:
    - {time: 1.0, position: [3.5, 3.5], uavs: 1}
    - {time: 4.0, position: [2.0, 3.0], uavs: 2}
service_time: 1.0
)";

// Crazyswarm2's layout (crazyflie/config/crazyflies.yaml): a disabled robot first, names other than the
// vehicles' ids, a type section and global settings the reader leaves alone.
std::string crazyflies(double x1, double y1) {
  std::ostringstream s;
  s << "robots:\n"
       "  cf3:\n    enabled: false\n    uri: radio://0/80/2M/E7E7E7E703\n    initial_position: [0.0, 0.0, 0.0]\n    type: cf21\n"
       "  cf7:\n    enabled: true\n    uri: radio://0/80/2M/E7E7E7E707\n    initial_position: ["
    << x1 << ", " << y1 << ", 1.0]\n    type: cf21\n"
       "  cf9:\n    enabled: true\n    uri: radio://0/80/2M/E7E7E7E709\n    initial_position: [2.0, 1.0, 1.0]\n    type: cf21\n"
       "robot_types:\n  cf21:\n    motion_capture:\n      enabled: true\n      marker: default_single_marker\n"
       "all:\n  firmware_logging:\n    enabled: true\n    default_topics:\n      pose:\n        frequency: 100\n"
       "  firmware_params:\n    stabilizer:\n      controller: 1\n";
  return s.str();
}

struct Files {
  fs::path dir, scenario, cfs;
  explicit Files(const std::string& tag, double x1 = 1.0, double y1 = 1.0) {
    dir = fs::temp_directory_path() / ("eventfleet-cs2-" + tag + "-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    scenario = dir / "pair.yaml";
    cfs = dir / "crazyflies.yaml";
    std::ofstream(scenario) << kScenario;
    std::ofstream(cfs) << crazyflies(x1, y1);
  }
  ~Files() { fs::remove_all(dir); }
};

std::string domain_env(int offset) {
  return "ROS_DOMAIN_ID=" + std::to_string(100 + (::getpid() + offset) % 100) + " EVENTFLEET_HEARTBEAT_PERIOD=2 ";
}

}  // namespace

TEST(Crazyswarm2, FullStateCarriesTheSetPointAsCrazyswarm2ReadsIt) {
  Setpoint s;
  s.position = {1.25, -0.5, 0.75};
  s.velocity = {0.3, 0.2, -0.1};
  s.acceleration = {0.05, -0.02, 0.01};
  s.yaw = 0.4;
  const auto m = bridge::full_state_msg(s, 12.5);
  EXPECT_EQ(m.header.stamp.sec, 12);
  EXPECT_EQ(m.header.stamp.nanosec, 500000000u);
  EXPECT_STREQ(m.header.frame_id, "world");
  EXPECT_EQ(m.pose.position.x, 1.25);
  EXPECT_EQ(m.twist.linear.y, 0.2);
  EXPECT_EQ(m.acc.z, 0.01);
  EXPECT_EQ(m.twist.angular.x, 0.0);
  // The yaw as a quaternion about z: (0, 0, sin(yaw/2), cos(yaw/2)).
  EXPECT_NEAR(m.pose.orientation.z, std::sin(0.2), 1e-15);
  EXPECT_NEAR(m.pose.orientation.w, std::cos(0.2), 1e-15);
  EXPECT_EQ(m.pose.orientation.x, 0.0);
  const auto back = bridge::setpoint_of(m);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->position, s.position);
  EXPECT_EQ(back->velocity, s.velocity);
  EXPECT_EQ(back->acceleration, s.acceleration);
  EXPECT_NEAR(back->yaw, 0.4, 1e-12);
  // The type name a ROS 2 node subscribes with.
  EXPECT_STREQ(crazyflie_interfaces_msg_dds__FullState__desc.m_typename, "crazyflie_interfaces::msg::dds_::FullState_");
  EXPECT_EQ(bridge::cmd_full_state_topic("cf7"), "rt/cf7/cmd_full_state");
}

TEST(Crazyswarm2, MalformedSetPointsAndPosesAreDropped) {
  auto m = bridge::full_state_msg(Setpoint{}, 1.0);
  m.acc.y = std::nan("");
  EXPECT_FALSE(bridge::setpoint_of(m));
  m = bridge::full_state_msg(Setpoint{}, 1.0);
  m.pose.orientation = {0.0, 0.0, 0.0, 0.0};
  EXPECT_FALSE(bridge::setpoint_of(m));
  VehicleState st;
  st.position = {1.0, 2.0, 1.0};
  auto p = bridge::pose_msg(st, 3.25);
  const auto good = bridge::pose_of(p);
  ASSERT_TRUE(good);
  EXPECT_EQ(good->position, st.position);
  EXPECT_EQ(good->stamp, 3.25);
  p.pose.position.z = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(bridge::pose_of(p));
  p = bridge::pose_msg(st, 3.25);
  p.pose.orientation.w = 2.0;
  EXPECT_FALSE(bridge::pose_of(p));
}

TEST(Crazyswarm2, TheCrazyfliesFileNamesWhichCrazyflieFliesWhichVehicle) {
  const Scenario sc = parse_scenario(kScenario, "pair.yaml", ".");
  const CrazyfliesFile f = parse_crazyflies(crazyflies(1.0, 1.0), "crazyflies.yaml");
  ASSERT_EQ(f.robots.size(), 3u);
  EXPECT_FALSE(f.robots[0].enabled);
  ASSERT_TRUE(f.pose_frequency);
  EXPECT_EQ(*f.pose_frequency, 100.0);
  // No robot of a vehicle's name: the enabled ones in file order (cf3 is disabled).
  EXPECT_EQ(f.for_vehicle(sc, 0).name, "cf7");
  EXPECT_EQ(f.for_vehicle(sc, 1).name, "cf9");
  EXPECT_EQ(f.for_vehicle(sc, 1).initial_position, Vec3(2.0, 1.0, 1.0));
  // A robot named as a vehicle flies it; the others fill in, in order.
  const CrazyfliesFile g = parse_crazyflies(
      "robots:\n  cf1: {enabled: true, initial_position: [0, 0, 0]}\n  uav2: {enabled: true, initial_position: [0, 0, 0]}\n",
      "g.yaml");
  EXPECT_EQ(g.for_vehicle(sc, 0).name, "cf1");
  EXPECT_EQ(g.for_vehicle(sc, 1).name, "uav2");
  // Too few enabled robots.
  const CrazyfliesFile one = parse_crazyflies("robots:\n  cf1: {enabled: true, initial_position: [0, 0, 0]}\n", "one.yaml");
  EXPECT_EQ(one.for_vehicle(sc, 0).name, "cf1");
  try {
    (void)one.for_vehicle(sc, 1);
    ADD_FAILURE() << "no Crazyflie for uav2, yet no error";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("no enabled Crazyflie for vehicle 'uav2'"), std::string::npos) << e.what();
  }
}

TEST(Crazyswarm2, ABadCrazyfliesFileIsNamedWithItsPlace) {
  const auto message = [](const std::string& text) {
    try {
      (void)parse_crazyflies(text, "cf.yaml");
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(message("robots:\n  cf1: {enabled: yes, initial_position: [0, 0, 0]}\n"),
            "cf.yaml:2:18: robots.cf1.enabled: expected true or false");
  EXPECT_EQ(message("robots:\n  cf1: {initial_position: [0, .nan, 0]}\n"),
            "cf.yaml:2:31: robots.cf1.initial_position[1]: '.nan' is not a finite number");
  EXPECT_EQ(message("robots:\n  cf1: {initial_position: [0, 0]}\n"),
            "cf.yaml:2:27: robots.cf1.initial_position: expected 3 numbers, found 2");
  EXPECT_EQ(message("robots:\n  cf1: {enabled: true}\n"), "cf.yaml:2:8: robots.cf1: missing required key 'initial_position'");
  EXPECT_EQ(message("robots:\n  9cf: {initial_position: [0, 0, 0]}\n"),
            "cf.yaml:2:3: robots.9cf: '9cf' is not a ROS name (letters, digits and _, not starting with a digit)");
  EXPECT_EQ(message("robot_types: {}\n"), "cf.yaml:1:1: (top): missing required key 'robots'");
}

TEST(Crazyswarm2, CommandLineMistakesExitWith2) {
  const Files f("cli");
  const auto no_file = test::run_eventfleet("fleet " + f.scenario.string() + " --backend crazyswarm2 --json");
  EXPECT_EQ(no_file.status, 2) << no_file.err;
  EXPECT_NE(no_file.err.find("needs --crazyflies"), std::string::npos) << no_file.err;
  EXPECT_TRUE(no_file.out.empty());
  const auto bad_backend = test::run_eventfleet("uav " + f.scenario.string() + " --id uav1 --backend gazebo");
  EXPECT_EQ(bad_backend.status, 2) << bad_backend.err;
  std::ofstream(f.dir / "one.yaml") << "robots:\n  cf1: {enabled: true, initial_position: [1, 1, 1]}\n";
  const auto too_few = test::run_eventfleet("fleet " + f.scenario.string() + " --backend crazyswarm2 --crazyflies " +
                                            (f.dir / "one.yaml").string());
  EXPECT_EQ(too_few.status, 2) << too_few.err;
  EXPECT_NE(too_few.err.find("no enabled Crazyflie for vehicle 'uav2'"), std::string::npos) << too_few.err;
  const auto without = test::run_eventfleet("uav " + f.scenario.string() + " --id uav1 --crazyflies " + f.cfs.string());
  EXPECT_EQ(without.status, 2) << without.err;
}

TEST(Crazyswarm2, ACrazyflieAwayFromItsStartIsRefused) {
  const Files f("far", 3.0, 3.0);  // cf7 hovers 2.8 m from uav1's start
  const std::string env = domain_env(70);
  test::Result server;
  std::thread stand_in([&] {
    server = test::run_command(env + EVENTFLEET_CRAZYSWARM2_STAND_IN + " " + f.cfs.string() + " 8");
  });
  const auto uav = test::run_command(env + EVENTFLEET_BINARY + " uav " + f.scenario.string() +
                                     " --id uav1 --backend crazyswarm2 --crazyflies " + f.cfs.string());
  stand_in.join();
  EXPECT_EQ(uav.status, 2) << uav.err;
  EXPECT_NE(uav.err.find("the Crazyflie cf7 is at (3.000, 3.000, 1.000)"), std::string::npos) << uav.err;
  EXPECT_EQ(server.status, 0) << server.err;
}

TEST(Crazyswarm2, AFleetOfCrazyfliesServesItsEventsOnWallTimeAndLands) {
  const Files f("mission");
  const std::string env = domain_env(75);
  const int duration = 16;
  test::Result server;
  std::thread stand_in([&] {
    // (exec: the stand-in in the shell's place, so that the TERM below reaches it alone.)
    server = test::run_command(env + "exec " + EVENTFLEET_CRAZYSWARM2_STAND_IN + " " + f.cfs.string() + " " +
                               std::to_string(duration + 25));
  });
  const auto began = std::chrono::steady_clock::now();
  const auto fleet = test::run_command(env + EVENTFLEET_BINARY + " fleet " + f.scenario.string() +
                                       " --backend crazyswarm2 --crazyflies " + f.cfs.string() + " --json --quiet --duration " +
                                       std::to_string(duration) + " --out " + (f.dir / "out").string());
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
  test::run_command("pkill -TERM -f -- '[c]razyswarm2_stand_in " + f.cfs.string() + "'");
  stand_in.join();
  ASSERT_EQ(fleet.status, 0) << fleet.err;
  // Wall time: the lock-step is paced at one simulated second a second.
  EXPECT_GE(wall, duration - 0.5);
  const auto doc = nlohmann::json::parse(fleet.out);
  EXPECT_EQ(doc["summary"]["generated"].get<int>(), 2) << doc["summary"];
  EXPECT_EQ(doc["summary"]["served"].get<int>(), 2) << doc["summary"];
  // The Crazyflies took the set-points (100 a second while flying), none malformed, and were landed.
  ASSERT_EQ(server.status, 0) << server.err;
  std::cout << "stand-in: " << server.out << "fleet: " << fleet.err;
  const auto cfs = nlohmann::json::parse(server.out);
  for (const char* cf : {"cf7", "cf9"}) {
    EXPECT_GT(cfs[cf]["setpoints"].get<int>(), 80 * duration) << cfs;
    EXPECT_EQ(cfs[cf]["malformed"].get<int>(), 0) << cfs;
    EXPECT_TRUE(cfs[cf]["landed"].get<bool>()) << cfs;
    EXPECT_LT(cfs[cf]["position"][2].get<double>(), 0.05) << cfs;
  }
  EXPECT_NE(fleet.err.find("landing the Crazyflie cf7"), std::string::npos) << fleet.err;
  // The trajectory is the Crazyflies' measured one: the served event's UAVs went there, and the two kept
  // their separation at every sample.
  std::ifstream csv(f.dir / "out" / "trajectory.csv");
  ASSERT_TRUE(csv) << "no trajectory.csv";
  std::string line;
  std::getline(csv, line);
  double closest = 1e9, nearest_event = 1e9;
  int samples = 0;
  std::map<double, std::vector<std::array<double, 3>>> at;
  while (std::getline(csv, line)) {
    std::istringstream row(line);
    std::string cell;
    std::vector<std::string> cells;
    while (std::getline(row, cell, ',')) cells.push_back(cell);
    ASSERT_GE(cells.size(), 5u) << line;
    const double t = std::stod(cells[0]);
    const std::array<double, 3> p{std::stod(cells[2]), std::stod(cells[3]), std::stod(cells[4])};
    at[t].push_back(p);
    nearest_event = std::min(nearest_event, std::hypot(p[0] - 3.5, p[1] - 3.5));
    ++samples;
  }
  for (const auto& [t, ps] : at)
    if (ps.size() == 2) closest = std::min(closest, std::hypot(ps[0][0] - ps[1][0], ps[0][1] - ps[1][1]));
  EXPECT_GT(samples, 50 * duration);
  EXPECT_LT(nearest_event, 0.15);
  EXPECT_GE(closest, 0.5);
}
