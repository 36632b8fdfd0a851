// Crazyswarm2's robot list (crazyflies_file.hpp).
#include "scenario/crazyflies_file.hpp"

#include <cctype>
#include <fstream>

#include <fmt/format.h>

#include "core/error.hpp"
#include "scenario/yaml_reader.hpp"
#include "scenario/yaml_tree.hpp"

namespace ef {

CrazyfliesFile parse_crazyflies(std::string_view text, const std::string& name) {
  const yaml::Node root = yaml::parse(text, name);
  const yaml::Reader r(name);
  r.expect(root, yaml::Node::Kind::map, "");
  CrazyfliesFile out;
  out.file = name;
  const yaml::Node& robots = r.require(root, "", "robots");
  r.expect(robots, yaml::Node::Kind::map, "robots");
  for (const auto& [key, value] : robots.entries) {
    const std::string path = yaml::Reader::join("robots", key.value);
    Crazyflie cf;
    cf.name = r.string(key, path);
    // A ROS name: letters, digits and underscores, not starting with a digit (ROS 2 "Topic and Service
    // name design": each token of a name).
    const bool valid = std::isalpha(static_cast<unsigned char>(cf.name[0])) || cf.name[0] == '_';
    if (!valid || cf.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_") != std::string::npos)
      r.fail(key, path, fmt::format("'{}' is not a ROS name (letters, digits and _, not starting with a digit)", cf.name));
    r.expect(value, yaml::Node::Kind::map, path);
    if (const auto* e = value.find("enabled")) cf.enabled = r.boolean(*e, path + ".enabled");
    if (const auto* u = value.find("uri")) cf.uri = r.string(*u, path + ".uri");
    if (const auto* t = value.find("type")) cf.type = r.string(*t, path + ".type");
    cf.initial_position = r.vector(r.require(value, path, "initial_position"), path + ".initial_position", 3, 3);
    out.robots.push_back(std::move(cf));
  }
  if (const auto* all = root.find("all"); all && all->kind == yaml::Node::Kind::map)
    if (const auto* logging = all->find("firmware_logging"); logging && logging->kind == yaml::Node::Kind::map)
      if (const auto* topics = logging->find("default_topics"); topics && topics->kind == yaml::Node::Kind::map)
        if (const auto* pose = topics->find("pose"); pose && pose->kind == yaml::Node::Kind::map)
          if (const auto* f = pose->find("frequency"))
            out.pose_frequency = r.positive(*f, "all.firmware_logging.default_topics.pose.frequency");
  return out;
}

CrazyfliesFile load_crazyflies(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throw ScenarioError(name + ": is a directory, not a crazyflies.yaml");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ScenarioError(name + ": cannot open the Crazyflies file");
  std::string text;
  char buffer[65536];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    text.append(buffer, static_cast<std::size_t>(in.gcount()));
    if (text.size() > yaml::max_input_bytes) throw ScenarioError(name + ": file is over the 1 MiB limit");
  }
  return parse_crazyflies(text, name);
}

const Crazyflie& CrazyfliesFile::for_vehicle(const Scenario& scenario, std::size_t index) const {
  const std::string& id = scenario.vehicles.at(index).id;
  for (const auto& cf : robots)
    if (cf.enabled && cf.name == id) return cf;
  // Else by position: the vehicles that have no robot of their name, in fleet order, take the enabled
  // robots that are no vehicle's name, in file order.
  const auto named = [&](const std::string& n) { return scenario.vehicle_index(n) >= 0; };
  std::size_t rank = 0;
  for (std::size_t v = 0; v < index; ++v) {
    const std::string& other = scenario.vehicles[v].id;
    bool has_own = false;
    for (const auto& cf : robots) has_own = has_own || (cf.enabled && cf.name == other);
    if (!has_own) ++rank;
  }
  for (const auto& cf : robots) {
    if (!cf.enabled || named(cf.name)) continue;
    if (rank == 0) return cf;
    --rank;
  }
  std::size_t enabled = 0;
  for (const auto& cf : robots) enabled += cf.enabled;
  throw ScenarioError(fmt::format("{}: no enabled Crazyflie for vehicle '{}' (none named so, and {} enabled in all for "
                                  "the scenario's {} vehicles)", file, id, enabled, scenario.vehicles.size()));
}

}  // namespace ef
