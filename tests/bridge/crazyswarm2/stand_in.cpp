// A stand-in for Crazyswarm2's server with its Crazyflies, for the tests of `--backend crazyswarm2`: for
// every enabled robot of a crazyflies.yaml it takes /<cf>/cmd_full_state (crazyflie_interfaces/FullState)
// and publishes /<cf>/pose (geometry_msgs/PoseStamped, frame "world", stamped with the wall clock) at
// 100 Hz, on wall time, as the server does. Each Crazyflie is the simulated Crazyflie 2.0 with its PID
// cascade (control/flight_stack.hpp: the firmware's position and attitude loops stand in for the real
// on-board ones), hovering at its initial_position until its first set-point. A vehicle that reaches the
// floor (z = 0) with its set-point at most 10 cm above it is down, its motors stopped.
//
//   crazyswarm2_stand_in CRAZYFLIES.yaml [SECONDS]
//
// It takes eventfleet's host-only DDS configuration unless CYCLONEDDS_URI is set.
// It runs until SIGTERM/SIGINT (or SECONDS of wall time), then prints one JSON line on stdout: per robot
// the set-points taken, the malformed ones dropped, and where it ended.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "../fleet_test_support.hpp"
#include "bridge/dds.hpp"
#include "core/error.hpp"
#include "bridge/full_state.hpp"
#include "bridge/messages.hpp"
#include "bridge/topics.hpp"
#include "individual/control/flight_stack.hpp"
#include "scenario/crazyflies_file.hpp"
#include "vehicle/quadcopter_params.hpp"

namespace {
std::atomic<bool> stop{false};
void on_signal(int) { stop = true; }

struct Robot {
  std::string name;
  ef::control::FlightStack stack;
  std::optional<ef::Setpoint> setpoint;
  int taken = 0, malformed = 0;
  ef::bridge::Reader<ef::bridge::FullStateMsg> commands;
  ef::bridge::Writer<ef::bridge::PoseStampedMsg> pose;
  Robot(const ef::bridge::Participant& p, const ef::Crazyflie& cf)
      : name(cf.name),
        stack(ef::vehicle::crazyflie2()),
        commands(p, &crazyflie_interfaces_msg_dds__FullState__desc, ef::bridge::cmd_full_state_topic(cf.name),
                 ef::bridge::QosProfile::ros_default),
        pose(p, &geometry_msgs_msg_dds__PoseStamped__desc, ef::bridge::pose_topic(cf.name), ef::bridge::QosProfile::ros_default) {
    stack.reset_hover(cf.initial_position);
    setpoint = ef::Setpoint{};  // holding where it hovers: not one taken
    setpoint->position = cf.initial_position;
  }
};
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: crazyswarm2_stand_in CRAZYFLIES.yaml [SECONDS]\n";
    return 2;
  }
  try {
    const ef::CrazyfliesFile file = ef::load_crazyflies(argv[1]);
    const double limit = argc > 2 ? std::stod(argv[2]) : 1e9;
    // The fleet's host-only DDS, unless CYCLONEDDS_URI says otherwise (as eventfleet's processes do).
    if (const char* uri = std::getenv("CYCLONEDDS_URI"); !uri || !*uri) ef::test::keep_to_this_host();
    std::signal(SIGTERM, on_signal);
    std::signal(SIGINT, on_signal);
    ef::bridge::Participant participant(ef::bridge::ros_domain_id());
    std::vector<std::unique_ptr<Robot>> robots;
    for (const auto& cf : file.robots)
      if (cf.enabled) robots.push_back(std::make_unique<Robot>(participant, cf));
    const auto start = std::chrono::steady_clock::now();
    auto next = start;
    while (!stop && std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < limit) {
      next += std::chrono::milliseconds(10);
      const double wall = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
      for (auto& r : robots) {
        r->commands.take([&](const ef::bridge::FullStateMsg& msg) {
          if (auto s = ef::bridge::setpoint_of(msg)) {
            r->setpoint = s;
            ++r->taken;
          } else {
            ++r->malformed;
          }
        });
        // On the floor (z = 0, where the model has none) with a set-point at most 10 cm above it: down.
        if (r->setpoint->position.z() <= 0.1 && r->stack.state().position.z() <= 0.0 &&
            r->stack.mode() == ef::control::FlightMode::flying)
          r->stack.land(0.0);
        for (int k = 0; k < ef::control::FlightStack::position_period; ++k) r->stack.step(*r->setpoint);
        r->pose.write(ef::bridge::pose_msg(r->stack.state(), wall));
      }
      std::this_thread::sleep_until(next);
    }
    nlohmann::json out = nlohmann::json::object();
    for (const auto& r : robots) {
      const auto p = r->stack.state().position;
      out[r->name] = {{"setpoints", r->taken}, {"malformed", r->malformed}, {"position", {p.x(), p.y(), p.z()}},
                      {"landed", r->stack.mode() == ef::control::FlightMode::landed}};
    }
    std::cout << out.dump() << std::endl;
    return 0;
  } catch (const ef::InputError& e) {
    std::cerr << "crazyswarm2_stand_in: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "crazyswarm2_stand_in: " << e.what() << "\n";
    return 1;
  }
}
