// The mission's MCAP log (see mcap_log.hpp): the channels and their JSON Schemas, and what each record()
// writes. The foxglove.* schemas carry the fields of Foxglove's message types that the log fills in
// (foxglove/schemas); the eventfleet.* ones are this project's own. MCAP itself: https://mcap.dev/spec.
#include "commands/mcap_log.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "io/foxglove_json.hpp"

namespace ef::commands {

namespace {

using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

std::uint64_t time_ns(double seconds) {
  if (!(seconds > 0.0)) return 0;
  return static_cast<std::uint64_t>(std::llround(seconds * 1e9));
}

// A finite number as JSON text, rounded to 1e-6 (a micrometre, as trajectory.csv; the shorter digits
// compress several times better than full doubles); anything else as null.
std::string number(double v) {
  if (!std::isfinite(v)) return "null";
  const double r = std::round(v * 1e6) / 1e6;
  return fmt::format("{}", r == 0.0 ? 0.0 : r);  // never "-0"
}

json time_json(std::uint64_t ns) { return {{"sec", ns / 1000000000u}, {"nsec", ns % 1000000000u}}; }
using io::foxglove::colour;
using io::foxglove::identity_pose;
using io::foxglove::vec3;
json vec3(const Vec3& p) { return vec3(p.x(), p.y(), p.z()); }
json vehicle_colour(int index, double alpha) { return io::foxglove::palette_colour(index, alpha); }

// A foxglove.SceneEntity with every primitive list present (Foxglove's 3D panel expects them all).
json entity(const std::string& id, std::uint64_t ns, json metadata = json::array()) {
  return {{"timestamp", time_json(ns)}, {"frame_id", "world"}, {"id", id},
          {"lifetime", {{"sec", 0}, {"nsec", 0}}}, {"frame_locked", false}, {"metadata", std::move(metadata)},
          {"arrows", json::array()}, {"cubes", json::array()}, {"spheres", json::array()},
          {"cylinders", json::array()}, {"lines", json::array()}, {"triangles", json::array()},
          {"texts", json::array()}, {"models", json::array()}};
}

json text_marker(const Vec3& at, const std::string& text) {
  return {{"pose", identity_pose(at.x(), at.y(), at.z())}, {"billboard", true}, {"font_size", 14.0},
          {"scale_invariant", true}, {"color", colour(1, 1, 1, 1)}, {"text", text}};
}

// --- JSON Schemas -------------------------------------------------------------------------------

json object_schema(json properties, std::vector<std::string> required = {}) {
  json s = {{"type", "object"}, {"properties", std::move(properties)}};
  if (!required.empty()) s["required"] = std::move(required);
  return s;
}
json type_schema(const char* type, const char* description = nullptr) {
  json s = {{"type", type}};
  if (description) s["description"] = description;
  return s;
}
json time_schema(const char* description) {
  json s = object_schema({{"sec", {{"type", "integer"}, {"minimum", 0}}},
                          {"nsec", {{"type", "integer"}, {"minimum", 0}, {"maximum", 999999999}}}},
                         {"sec", "nsec"});
  s["title"] = "time";
  s["description"] = description;
  return s;
}
json vector3_schema(const char* description) {
  json s = object_schema({{"x", type_schema("number")}, {"y", type_schema("number")}, {"z", type_schema("number")}},
                         {"x", "y", "z"});
  s["title"] = "foxglove.Vector3";
  s["description"] = description;
  return s;
}
json pose_schema() {
  json q = object_schema({{"x", type_schema("number")}, {"y", type_schema("number")}, {"z", type_schema("number")},
                          {"w", type_schema("number")}},
                         {"x", "y", "z", "w"});
  q["title"] = "foxglove.Quaternion";
  q["description"] = "Orientation";
  json s = object_schema({{"position", vector3_schema("Position (m)")}, {"orientation", std::move(q)}},
                         {"position", "orientation"});
  s["title"] = "foxglove.Pose";
  return s;
}
json colour_schema() {
  json s = object_schema({{"r", type_schema("number")}, {"g", type_schema("number")}, {"b", type_schema("number")},
                          {"a", type_schema("number")}},
                         {"r", "g", "b", "a"});
  s["title"] = "foxglove.Color";
  return s;
}
json with_title(json s, const char* title, const char* description) {
  s["$schema"] = "https://json-schema.org/draft/2020-12/schema";
  s["title"] = title;
  s["description"] = description;
  return s;
}

std::string pose_in_frame_schema() {
  return with_title(object_schema({{"timestamp", time_schema("Simulated time of the pose")},
                                   {"frame_id", type_schema("string", "Frame of reference: world")},
                                   {"pose", pose_schema()}},
                                  {"timestamp", "frame_id", "pose"}),
                    "foxglove.PoseInFrame",
                    "A vehicle's position in the world frame (to 1e-6 m); its yaw faces the horizontal velocity")
      .dump();
}

std::string scene_update_schema() {
  const json primitive = object_schema({{"pose", pose_schema()}, {"size", vector3_schema("Size (m)")},
                                        {"color", colour_schema()}},
                                       {"pose", "size", "color"});
  const json text = object_schema({{"pose", pose_schema()}, {"billboard", type_schema("boolean")},
                                   {"font_size", type_schema("number")}, {"scale_invariant", type_schema("boolean")},
                                   {"color", colour_schema()}, {"text", type_schema("string")}},
                                  {"pose", "billboard", "font_size", "scale_invariant", "color", "text"});
  const json key_value = object_schema({{"key", type_schema("string")}, {"value", type_schema("string")}}, {"key", "value"});
  const json others = {{"type", "array"}, {"items", {{"type", "object"}}}};
  json entity_schema = object_schema(
      {{"timestamp", time_schema("Simulated time of the entity")},
       {"frame_id", type_schema("string")},
       {"id", type_schema("string", "Replaces the entity of the same id")},
       {"lifetime", time_schema("How long it shows; zero: until replaced")},
       {"frame_locked", type_schema("boolean")},
       {"metadata", {{"type", "array"}, {"items", key_value}}},
       {"arrows", others},
       {"cubes", {{"type", "array"}, {"items", primitive}}},
       {"spheres", {{"type", "array"}, {"items", primitive}}},
       {"cylinders", others},
       {"lines", others},
       {"triangles", others},
       {"texts", {{"type", "array"}, {"items", text}}},
       {"models", others}},
      {"timestamp", "frame_id", "id", "lifetime", "frame_locked", "metadata", "arrows", "cubes", "spheres",
       "cylinders", "lines", "triangles", "texts", "models"});
  entity_schema["title"] = "foxglove.SceneEntity";
  const json deletion = object_schema({{"timestamp", time_schema("")}, {"type", type_schema("integer")},
                                       {"id", type_schema("string")}});
  return with_title(object_schema({{"deletions", {{"type", "array"}, {"items", deletion}}},
                                   {"entities", {{"type", "array"}, {"items", std::move(entity_schema)}}}},
                                  {"deletions", "entities"}),
                    "foxglove.SceneUpdate", "Entities to show in the 3D panel")
      .dump();
}

json nullable(const char* type) { return {{"type", json::array({type, "null"})}}; }
json string_array() { return {{"type", "array"}, {"items", {{"type", "string"}}}}; }

std::string goals_schema() {
  const json vehicle = object_schema(
      {{"id", type_schema("string")},
       {"status", {{"type", "string"}, {"enum", {"free", "assigned", "serving", "failed"}}}},
       {"event", nullable("integer")},
       {"position", vector3_schema("Where the vehicle is (m)")},
       {"goal", vector3_schema("Where it flies: its coverage target, or its slot at the event (m)")},
       {"path", {{"type", "array"}, {"items", vector3_schema("A waypoint")}, {"description", "Waypoints still to fly"}}}},
      {"id", "status", "event", "position", "goal", "path"});
  return with_title(object_schema({{"timestamp", time_schema("Simulated time")},
                                   {"vehicles", {{"type", "array"}, {"items", vehicle}}}},
                                  {"timestamp", "vehicles"}),
                    "eventfleet.Goals", "Every vehicle's goal, status and event, sent when any of them changes")
      .dump();
}

std::string event_schema() {
  return with_title(
             object_schema({{"timestamp", time_schema("Simulated time of this state")},
                            {"id", type_schema("integer")},
                            {"time", type_schema("number", "When the event appeared (s)")},
                            {"position", vector3_schema("Where (m)")},
                            {"uavs", {{"type", "integer"}, {"minimum", 1}, {"description", "UAVs it needs at once"}}},
                            {"source", {{"type", "string"}, {"enum", {"scripted", "poisson", "external"}}}},
                            {"state",
                             {{"type", "string"},
                              {"enum", {"waiting", "assigned", "served", "done", "unserved", "rejected"}}}},
                            {"vehicles", string_array()},
                            {"served", type_schema("boolean", "All its UAVs arrived")},
                            {"done", type_schema("boolean", "Its service finished, or it was rejected")},
                            {"rejected", type_schema("boolean")},
                            {"reason", type_schema("string", "Why it is unserved (empty otherwise)")},
                            {"waiting_time", nullable("number")}},
                           {"timestamp", "id", "time", "position", "uavs", "source", "state", "vehicles", "served",
                            "done", "rejected", "reason", "waiting_time"}),
             "eventfleet.Event", "An event when it appears and whenever its state changes")
      .dump();
}

std::string assignment_schema() {
  return with_title(object_schema({{"timestamp", time_schema("Simulated time")},
                                   {"event", type_schema("integer")},
                                   {"uavs", type_schema("integer")},
                                   {"vehicles", string_array()},
                                   {"ever", string_array()}},
                                  {"timestamp", "event", "uavs", "vehicles", "ever"}),
                    "eventfleet.Assignment",
                    "The vehicles on an event now (vehicles) and all ever sent to it (ever), when they change")
      .dump();
}

// --- what is compared between records ----------------------------------------------------------

struct GoalState {
  sim::VehicleStatus status = sim::VehicleStatus::free;
  int event = -1;
  Vec3 goal = Vec3::Zero();
  bool operator==(const GoalState& o) const { return status == o.status && event == o.event && goal == o.goal; }
};

struct EventState {
  bool served = false, done = false, rejected = false;
  std::vector<std::string> vehicles;
  std::optional<double> waiting_time;
  std::string reason;
  bool operator==(const EventState&) const = default;
};

const char* event_state(const sim::EventView& e) {
  if (e.rejected) return "rejected";
  if (e.done) return e.served ? "done" : "unserved";
  if (e.served) return "served";
  return e.vehicles.empty() ? "waiting" : "assigned";
}

}  // namespace

struct McapLog::Impl {
  io::mcap::McapWriter writer;
  // What the log needs of the scenario (a copy: the log does not hold on to the mission).
  Grid grid;
  int dims = 2;
  double altitude = 1.0;
  std::vector<std::string> ids;
  std::vector<std::uint16_t> pose_channels;
  std::uint16_t goals = 0, events = 0, assignments = 0, regions = 0, scene = 0;
  std::vector<double> yaw;  // per vehicle: the last heading (kept while it hovers)
  std::uint64_t records = 0;
  std::vector<GoalState> last_goals;
  std::map<int, EventState> last_events;
  std::map<int, std::vector<std::string>> last_assignments;
  std::optional<std::uint64_t> last_regions;
  double seconds = 0.0;

  Impl(const std::filesystem::path& path, const sim::Mission& mission, io::mcap::Compression compression,
       std::size_t chunk_size)
      : writer(path, compression, chunk_size),
        grid(mission.scenario().grid),
        dims(mission.scenario().domain.dims),
        altitude(mission.scenario().domain.altitude) {
    for (const auto& v : mission.scenario().vehicles) ids.push_back(v.id);
    const auto pose = writer.add_schema("foxglove.PoseInFrame", "jsonschema", pose_in_frame_schema());
    const auto update = writer.add_schema("foxglove.SceneUpdate", "jsonschema", scene_update_schema());
    for (const auto& id : ids) pose_channels.push_back(writer.add_channel(pose, "/" + id + "/pose", "json", {{"vehicle", id}}));
    goals = writer.add_channel(writer.add_schema("eventfleet.Goals", "jsonschema", goals_schema()), "/goals", "json");
    events = writer.add_channel(writer.add_schema("eventfleet.Event", "jsonschema", event_schema()), "/events", "json");
    assignments = writer.add_channel(writer.add_schema("eventfleet.Assignment", "jsonschema", assignment_schema()),
                                     "/assignments", "json");
    regions = writer.add_channel(update, "/regions", "json");
    scene = writer.add_channel(update, "/scene", "json");
    yaw.assign(ids.size(), 0.0);
  }

  void put(std::uint16_t channel, std::uint64_t ns, const std::string& payload) { writer.write(channel, ns, ns, payload); }

  void poses(const std::vector<sim::VehicleView>& vehicles, std::uint64_t ns) {
    for (std::size_t i = 0; i < vehicles.size() && i < pose_channels.size(); ++i) {
      const auto& v = vehicles[i];
      if (std::hypot(v.velocity.x(), v.velocity.y()) > 0.05) yaw[i] = std::atan2(v.velocity.y(), v.velocity.x());
      put(pose_channels[i], ns,
          fmt::format(R"({{"timestamp":{{"sec":{},"nsec":{}}},"frame_id":"world","pose":{{"position":{{"x":{},"y":{},"z":{}}},"orientation":{{"x":0,"y":0,"z":{},"w":{}}}}}}})",
                      ns / 1000000000u, ns % 1000000000u, number(v.position.x()), number(v.position.y()),
                      number(v.position.z()), number(std::sin(0.5 * yaw[i])), number(std::cos(0.5 * yaw[i]))));
    }
  }

  // /goals when any vehicle's status, event or goal changed; true when it did.
  bool goals_changed(const std::vector<sim::VehicleView>& vehicles, std::uint64_t ns) {
    std::vector<GoalState> now;
    for (const auto& v : vehicles) now.push_back({v.status, v.event, v.goal});
    if (now == last_goals) return false;
    last_goals = std::move(now);
    json list = json::array();
    for (const auto& v : vehicles) {
      json path = json::array();
      for (const auto& w : v.path) path.push_back(vec3(w));
      list.push_back({{"id", v.id}, {"status", sim::to_string(v.status)},
                      {"event", v.event >= 0 ? json(v.event) : json(nullptr)}, {"position", vec3(v.position)},
                      {"goal", vec3(v.goal)}, {"path", std::move(path)}});
    }
    put(goals, ns, json{{"timestamp", time_json(ns)}, {"vehicles", std::move(list)}}.dump());
    return true;
  }

  // /events for each event that is new or changed, then /assignments; true when any event changed.
  bool events_changed(const std::vector<sim::EventView>& list, const std::vector<sim::VehicleView>& vehicles,
                      std::uint64_t ns) {
    bool changed = false;
    for (const auto& e : list) {
      EventState state{e.served, e.done, e.rejected, e.vehicles, e.waiting_time, e.reason};
      auto it = last_events.find(e.id);
      if (it != last_events.end() && it->second == state) continue;
      last_events[e.id] = std::move(state);
      changed = true;
      put(events, ns,
          json{{"timestamp", time_json(ns)}, {"id", e.id}, {"time", e.time}, {"position", vec3(e.position)},
               {"uavs", e.uavs}, {"source", e.source}, {"state", event_state(e)}, {"vehicles", e.vehicles},
               {"served", e.served}, {"done", e.done}, {"rejected", e.rejected}, {"reason", e.reason},
               {"waiting_time", e.waiting_time ? json(*e.waiting_time) : json(nullptr)}}
              .dump());
    }
    std::map<int, std::vector<std::string>> now;
    for (const auto& v : vehicles)
      if (v.event >= 0) now[v.event].push_back(v.id);
    for (const auto& e : list) {
      const auto at = now.find(e.id);
      const std::vector<std::string> on = at == now.end() ? std::vector<std::string>{} : at->second;
      const auto was = last_assignments.find(e.id);
      if (was == last_assignments.end() ? on.empty() : was->second == on) continue;
      last_assignments[e.id] = on;
      put(assignments, ns,
          json{{"timestamp", time_json(ns)}, {"event", e.id}, {"uavs", e.uavs}, {"vehicles", on}, {"ever", e.vehicles}}
              .dump());
    }
    return changed;
  }

  // /scene: the open events as spheres and the goals as small boxes, with labels.
  void scene_update(const std::vector<sim::EventView>& list, const std::vector<sim::VehicleView>& vehicles,
                    std::uint64_t ns) {
    const bool flat = dims < 3;
    json markers = entity("events", ns);
    for (const auto& e : list) {
      if (e.done) continue;
      Vec3 at = e.position;
      if (flat) at.z() = altitude;
      const json c = e.served ? colour(0.1, 0.8, 0.2, 0.9) : colour(0.9, 0.1, 0.1, 0.9);
      markers["spheres"].push_back({{"pose", identity_pose(at.x(), at.y(), at.z())},
                                    {"size", vec3(0.25, 0.25, 0.25)}, {"color", c}});
      markers["texts"].push_back(text_marker(at + Vec3(0, 0, 0.3), fmt::format("event {} m={} {}", e.id, e.uavs,
                                                                               event_state(e))));
    }
    json targets = entity("goals", ns);
    for (std::size_t i = 0; i < vehicles.size(); ++i) {
      const auto& v = vehicles[i];
      targets["cubes"].push_back({{"pose", identity_pose(v.goal.x(), v.goal.y(), v.goal.z())},
                                  {"size", vec3(0.1, 0.1, 0.1)}, {"color", vehicle_colour(static_cast<int>(i), 0.6)}});
      targets["texts"].push_back(text_marker(v.goal + Vec3(0, 0, 0.15), v.id + " " + sim::to_string(v.status)));
    }
    put(scene, ns,
        json{{"deletions", json::array()}, {"entities", json::array({std::move(markers), std::move(targets)})}}.dump());
  }

  // /regions: Z^1 (each cell's closest free UAV) as one flat box per run of cells with the same owner
  // along x; in 3-D the layer at the flight altitude.
  void regions_update(const sim::RegionsView& r, std::uint64_t ns) {
    const int nx = grid.cells()[0], ny = dims > 1 ? grid.cells()[1] : 1;
    int layer = 0;
    double z = 0.0;
    if (dims >= 3) {
      const double h = grid.cell_size(2);
      layer = std::clamp(static_cast<int>(std::floor((altitude - grid.lo()[2]) / h)), 0,
                         grid.cells()[2] - 1);
      z = grid.centre_coord(2, layer);
    }
    std::map<int, int> cells;  // per owner index
    json metadata = json::array({{{"key", "version"}, {"value", std::to_string(r.version)}},
                                 {{"key", "levels"}, {"value", std::to_string(r.levels)}}});
    json boxes = json::array();
    if (!r.owner.empty() && r.owner.front().size() == grid.size()) {
      const auto& owner = r.owner.front();
      const double hx = grid.cell_size(0), hy = dims > 1 ? grid.cell_size(1) : 0.2;
      for (int j = 0; j < ny; ++j) {
        int i = 0;
        while (i < nx) {
          const int who = owner[grid.index(i, j, layer)];
          int end = i + 1;
          while (end < nx && owner[grid.index(end, j, layer)] == who) ++end;
          if (who >= 0) {
            cells[who] += end - i;
            const double x = grid.lo()[0] + 0.5 * (i + end) * hx;
            const double y = dims > 1 ? grid.centre_coord(1, j) : 0.0;
            boxes.push_back({{"pose", identity_pose(x, y, z - 0.005)},
                             {"size", vec3((end - i) * hx, hy, 0.01)},
                             {"color", vehicle_colour(who, 0.35)}});
          }
          i = end;
        }
      }
    }
    for (const auto& [who, count] : cells)
      if (who < static_cast<int>(ids.size()))
        metadata.push_back({{"key", "cells " + ids[static_cast<std::size_t>(who)]},
                            {"value", std::to_string(count)}});
    json regions_entity = entity("regions", ns, std::move(metadata));
    regions_entity["cubes"] = std::move(boxes);
    put(regions, ns, json{{"deletions", json::array()}, {"entities", json::array({std::move(regions_entity)})}}.dump());
  }

  void record(const sim::Mission& mission) {
    const std::uint64_t ns = time_ns(mission.time());
    const auto vehicles = mission.vehicles();
    const auto list = mission.events();
    poses(vehicles, ns);
    const bool goals_now = goals_changed(vehicles, ns);
    const bool events_now = events_changed(list, vehicles, ns);
    if (goals_now || events_now) scene_update(list, vehicles, ns);
    if (records % static_cast<std::uint64_t>(kRegionsEvery) == 0) {
      const auto r = mission.regions();
      if (!last_regions || *last_regions != r.version) {
        last_regions = r.version;
        regions_update(r, ns);
      }
    }
    ++records;
  }
};

McapLog::McapLog(const std::filesystem::path& path, const sim::Mission& mission, io::mcap::Compression compression,
                 std::size_t chunk_size)
    : impl_(std::make_unique<Impl>(path, mission, compression, chunk_size)) {}

McapLog::~McapLog() = default;

void McapLog::record(const sim::Mission& mission) {
  const auto t0 = Clock::now();
  impl_->record(mission);
  impl_->seconds += std::chrono::duration<double>(Clock::now() - t0).count();
}

void McapLog::close() {
  const auto t0 = Clock::now();
  impl_->writer.close();
  impl_->seconds += std::chrono::duration<double>(Clock::now() - t0).count();
}

std::uint64_t McapLog::messages() const { return impl_->writer.message_count(); }
std::uint64_t McapLog::bytes() const { return impl_->writer.bytes_written(); }
double McapLog::seconds() const { return impl_->seconds; }

}  // namespace ef::commands
