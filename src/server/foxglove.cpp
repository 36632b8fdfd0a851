// The Foxglove WebSocket protocol view of the mission (see foxglove.hpp).
#include "server/foxglove.hpp"

#include <array>
#include <cmath>

#include "io/foxglove_json.hpp"
#include "server/state_json.hpp"
#include "server/station.hpp"

namespace ef::server {

namespace {

using json = nlohmann::json;

json time_json(double seconds) {
  const std::uint64_t ns = foxglove_time_ns(seconds);
  return {{"sec", ns / 1000000000ULL}, {"nsec", ns % 1000000000ULL}};
}
using io::foxglove::colour;
using io::foxglove::identity_pose;
using io::foxglove::vec3;
json owner_colour(int index, double alpha) { return io::foxglove::palette_colour(index, alpha); }

json entity(const std::string& id, double time) {
  return {{"timestamp", time_json(time)}, {"frame_id", "world"}, {"id", id},
          {"lifetime", {{"sec", 0}, {"nsec", 0}}}, {"frame_locked", false}, {"metadata", json::array()},
          {"arrows", json::array()}, {"cubes", json::array()}, {"spheres", json::array()},
          {"cylinders", json::array()}, {"lines", json::array()}, {"triangles", json::array()},
          {"texts", json::array()}, {"models", json::array()}};
}

const json& time_schema() {
  static const json schema = {{"type", "object"},
                              {"properties", {{"sec", {{"type", "integer"}}}, {"nsec", {{"type", "integer"}}}}}};
  return schema;
}

std::string schema_for(FoxgloveChannel::Kind kind) {
  // Compact JSON schemas of the Foxglove message types used (the fields eventfleet fills in).
  const json vec = {{"type", "object"},
                    {"properties", {{"x", {{"type", "number"}}}, {"y", {{"type", "number"}}}, {"z", {{"type", "number"}}}}}};
  const json quat = {{"type", "object"},
                     {"properties",
                      {{"x", {{"type", "number"}}}, {"y", {{"type", "number"}}}, {"z", {{"type", "number"}}}, {"w", {{"type", "number"}}}}}};
  const json pose = {{"type", "object"}, {"properties", {{"position", vec}, {"orientation", quat}}}};
  switch (kind) {
    case FoxgloveChannel::Kind::pose:
      return json{{"title", "foxglove.PoseInFrame"}, {"type", "object"},
                  {"properties", {{"timestamp", time_schema()}, {"frame_id", {{"type", "string"}}}, {"pose", pose}}}}
          .dump();
    case FoxgloveChannel::Kind::scene:
      return json{{"title", "foxglove.SceneUpdate"},
                  {"type", "object"},
                  {"properties",
                   {{"deletions", {{"type", "array"}, {"items", {{"type", "object"}}}}},
                    {"entities",
                     {{"type", "array"},
                      {"items",
                       {{"type", "object"},
                        {"properties",
                         {{"timestamp", time_schema()}, {"frame_id", {{"type", "string"}}}, {"id", {{"type", "string"}}},
                          {"lifetime", time_schema()}, {"frame_locked", {{"type", "boolean"}}},
                          {"cubes", {{"type", "array"}}}, {"spheres", {{"type", "array"}}},
                          {"lines", {{"type", "array"}}}, {"texts", {{"type", "array"}}}}}}}}}}}}
          .dump();
    case FoxgloveChannel::Kind::log:
      return json{{"title", "foxglove.Log"}, {"type", "object"},
                  {"properties",
                   {{"timestamp", time_schema()}, {"level", {{"type", "integer"}}}, {"message", {{"type", "string"}}},
                    {"name", {{"type", "string"}}}, {"file", {{"type", "string"}}}, {"line", {{"type", "integer"}}}}}}
          .dump();
  }
  return "{}";
}

}  // namespace

std::uint64_t foxglove_time_ns(double seconds) {
  if (!(seconds > 0.0)) return 0;
  return static_cast<std::uint64_t>(std::llround(seconds * 1e9));
}

std::vector<FoxgloveChannel> foxglove_channels(const Scenario& scenario, std::uint32_t first_id) {
  std::vector<FoxgloveChannel> channels;
  std::uint32_t id = first_id;
  for (std::size_t i = 0; i < scenario.vehicles.size(); ++i)
    channels.push_back({id++, FoxgloveChannel::Kind::pose, static_cast<int>(i), "/" + scenario.vehicles[i].id + "/pose",
                        "foxglove.PoseInFrame"});
  channels.push_back({id++, FoxgloveChannel::Kind::scene, -1, "/scene", "foxglove.SceneUpdate"});
  channels.push_back({id++, FoxgloveChannel::Kind::log, -1, "/events", "foxglove.Log"});
  return channels;
}

json foxglove_server_info(const std::string& session_id) {
  return {{"op", "serverInfo"}, {"name", "eventfleet"}, {"capabilities", json::array()},
          {"supportedEncodings", json::array()}, {"metadata", json::object()}, {"sessionId", session_id}};
}

json foxglove_advertise(const std::vector<FoxgloveChannel>& channels) {
  json list = json::array();
  for (const auto& c : channels)
    list.push_back({{"id", c.id}, {"topic", c.topic}, {"encoding", "json"}, {"schemaName", c.schema_name},
                    {"schema", schema_for(c.kind)}, {"schemaEncoding", "jsonschema"}});
  return {{"op", "advertise"}, {"channels", std::move(list)}};
}

json foxglove_unadvertise(const std::vector<FoxgloveChannel>& channels) {
  json ids = json::array();
  for (const auto& c : channels) ids.push_back(c.id);
  return {{"op", "unadvertise"}, {"channelIds", std::move(ids)}};
}

std::string foxglove_pose(const sim::VehicleView& vehicle, double time) {
  return json{{"timestamp", time_json(time)}, {"frame_id", "world"},
              {"pose", identity_pose(vehicle.position.x(), vehicle.position.y(), vehicle.position.z())}}
      .dump();
}

std::string foxglove_scene(const Frame& frame, const Scenario& scenario, bool with_regions) {
  json entities = json::array();
  const double altitude = scenario.domain.dims == 3 ? scenario.domain.altitude : 0.0;
  if (with_regions && !frame.regions().owner.empty()) {
    // Z^1 as one flat box per horizontal run of cells with the same owner.
    json regions = entity("regions", frame.time);
    const Grid& grid = scenario.grid;
    const auto slice = map_slice(scenario);
    const auto& owner = frame.regions().owner.front();
    const int nx = grid.cells()[0], ny = grid.cells()[1];
    const double hx = grid.cell_size(0), hy = scenario.domain.dims > 1 ? grid.cell_size(1) : 0.2;
    if (owner.size() == grid.size()) {
      for (int j = 0; j < ny; ++j) {
        int i = 0;
        while (i < nx) {
          const int who = owner[slice[static_cast<std::size_t>(j * nx + i)]];
          int end = i + 1;
          while (end < nx && owner[slice[static_cast<std::size_t>(j * nx + end)]] == who) ++end;
          if (who >= 0) {
            const double x = grid.lo()[0] + 0.5 * (i + end) * hx;
            const double y = scenario.domain.dims > 1 ? grid.centre_coord(1, j) : 0.0;
            regions["cubes"].push_back({{"pose", identity_pose(x, y, altitude - 0.005)},
                                        {"size", vec3((end - i) * hx, hy, 0.01)},
                                        {"color", owner_colour(who, 0.35)}});
          }
          i = end;
        }
      }
    }
    entities.push_back(std::move(regions));
  }
  json paths = entity("paths", frame.time);
  json uavs = entity("uavs", frame.time);
  for (std::size_t i = 0; i < frame.vehicles.size(); ++i) {
    const auto& v = frame.vehicles[i];
    const int who = static_cast<int>(i);
    if (!v.path.empty()) {
      json points = json::array();
      points.push_back(vec3(v.position.x(), v.position.y(), v.position.z()));
      for (const auto& w : v.path) points.push_back(vec3(w.x(), w.y(), w.z()));
      paths["lines"].push_back({{"type", 0}, {"pose", identity_pose(0, 0, 0)}, {"thickness", 0.03},
                                {"scale_invariant", false}, {"points", std::move(points)},
                                {"color", owner_colour(who, 1.0)}, {"colors", json::array()}, {"indices", json::array()}});
    }
    const bool failed = v.status == sim::VehicleStatus::failed;
    uavs["spheres"].push_back({{"pose", identity_pose(v.position.x(), v.position.y(), v.position.z())},
                               {"size", vec3(0.15, 0.15, 0.15)},
                               {"color", failed ? colour(0.2, 0.2, 0.2, 1.0) : owner_colour(who, 1.0)}});
    uavs["texts"].push_back({{"pose", identity_pose(v.position.x(), v.position.y(), v.position.z() + 0.2)},
                             {"billboard", true}, {"font_size", 14.0}, {"scale_invariant", true},
                             {"color", colour(1, 1, 1, 1)}, {"text", v.id + " " + sim::to_string(v.status)}});
  }
  json events = entity("events", frame.time);
  for (const auto& e : frame.events) {
    if (e.done) continue;  // finished events leave the 3-D scene; the log keeps them
    json c = e.rejected ? colour(0.5, 0.5, 0.5, 0.8) : e.served ? colour(0.1, 0.8, 0.2, 0.9) : colour(0.9, 0.1, 0.1, 0.9);
    const double z = scenario.domain.dims == 3 ? e.position.z() : altitude;
    events["spheres"].push_back({{"pose", identity_pose(e.position.x(), e.position.y(), z)},
                                 {"size", vec3(0.25, 0.25, 0.25)}, {"color", std::move(c)}});
    events["texts"].push_back({{"pose", identity_pose(e.position.x(), e.position.y(), z + 0.3)}, {"billboard", true},
                               {"font_size", 14.0}, {"scale_invariant", true}, {"color", colour(1, 1, 1, 1)},
                               {"text", "event " + std::to_string(e.id) + " m=" + std::to_string(e.uavs)}});
  }
  entities.push_back(std::move(paths));
  entities.push_back(std::move(uavs));
  entities.push_back(std::move(events));
  return json{{"deletions", json::array()}, {"entities", std::move(entities)}}.dump();
}

std::string foxglove_log(const std::string& line, double time) {
  return json{{"timestamp", time_json(time)}, {"level", 2}, {"message", line}, {"name", "eventfleet"},
              {"file", ""}, {"line", 0}}
      .dump();
}

}  // namespace ef::server
