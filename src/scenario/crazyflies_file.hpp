// Crazyswarm2's robot list (its crazyflie/config/crazyflies.yaml: `robots:` maps each Crazyflie's name to
// `enabled`, `uri`, `initial_position`, `type`; `robot_types:` and `all:` hold its firmware settings), read
// for `eventfleet uav --backend crazyswarm2`: which Crazyflie flies which of the scenario's vehicles. It is
// Crazyswarm2's file, not ours: keys this reader does not use are left alone, and those it uses are checked
// (ScenarioError "file:line:col: robots.cf1.initial_position: ...").
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/scenario.hpp"
#include "core/vec.hpp"

namespace ef {

struct Crazyflie {
  std::string name;  // the ROS namespace: /<name>/cmd_full_state, /<name>/pose
  bool enabled = true;
  std::string uri;
  Vec3 initial_position = Vec3::Zero();
  std::string type;
};

struct CrazyfliesFile {
  std::vector<Crazyflie> robots;  // in file order
  // all.firmware_logging.default_topics.pose.frequency (Hz), where the file sets it: the rate of /<cf>/pose.
  std::optional<double> pose_frequency;

  // The Crazyflie that flies vehicle `index` of `scenario`: the enabled robot named as the vehicle's id,
  // else the index-th enabled robot in file order. Throws ScenarioError when there is none.
  const Crazyflie& for_vehicle(const Scenario& scenario, std::size_t index) const;

  std::string file;  // for messages
};

CrazyfliesFile parse_crazyflies(std::string_view text, const std::string& name);
CrazyfliesFile load_crazyflies(const std::filesystem::path& file);

}  // namespace ef
