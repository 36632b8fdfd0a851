// The JSON documents of the ground station (see state_json.hpp).
#include "server/state_json.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <string>

#include "server/codec.hpp"
#include "server/station.hpp"

namespace ef::server {

using json = nlohmann::json;

// Millimetres are plenty on a map and keep the message short. A value that is not finite (say, the
// smallest separation of a fleet of one) goes out as null, never as a made-up number.
json rounded(double value) {
  if (!std::isfinite(value)) return json(nullptr);
  return std::round(value * 1000.0) / 1000.0;
}

namespace {

json point(const Vec3& p, int dims) {
  json a = json::array();
  for (int d = 0; d < dims; ++d) a.push_back(rounded(p[d]));
  return a;
}

int slice_layer(const Scenario& scenario) {
  const Grid& grid = scenario.grid;
  if (grid.dims() < 3) return 0;
  const double h = grid.cell_size(2);
  const int k = static_cast<int>(std::floor((scenario.domain.altitude - grid.lo()[2]) / h));
  return std::clamp(k, 0, grid.cells()[2] - 1);
}

}  // namespace

std::vector<std::size_t> map_slice(const Scenario& scenario) {
  const Grid& grid = scenario.grid;
  const int k = slice_layer(scenario);
  std::vector<std::size_t> cells;
  cells.reserve(static_cast<std::size_t>(grid.cells()[0]) * static_cast<std::size_t>(grid.cells()[1]));
  for (int j = 0; j < grid.cells()[1]; ++j)
    for (int i = 0; i < grid.cells()[0]; ++i) cells.push_back(grid.index(i, j, k));
  return cells;
}

json event_json(const sim::EventView& e, int dims) {
  json item{{"id", e.id},
            {"position", point(e.position, dims)},
            {"uavs", e.uavs},
            {"served", e.served},
            {"time", rounded(e.time)},
            {"vehicles", e.vehicles},
            {"done", e.done},
            {"rejected", e.rejected},
            {"source", e.source}};
  item["waiting_time"] = e.waiting_time ? rounded(*e.waiting_time) : json(nullptr);
  if (e.rejected) item["reason"] = e.reason;
  return item;
}

json metrics_json(const sim::MissionMetrics& m) {
  return json{{"generated", m.generated},
              {"served", m.served},
              {"unserved", m.unserved},
              {"queued", m.queued},
              {"mean_waiting_time", rounded(m.mean_waiting_time)},
              {"p95_waiting_time", rounded(m.p95_waiting_time)},
              {"min_separation", rounded(m.min_separation)},
              {"separation_violations", m.separation_violations},
              {"distance_flown", rounded(m.distance_flown)},
              {"real_time_factor", rounded(m.real_time_factor)}};
}

json live_state_json(const Frame& frame, const Scenario& scenario) {
  const int dims = scenario.domain.dims;
  json vehicles = json::array();
  for (const auto& v : frame.vehicles) {
    json path = json::array();
    for (const auto& w : v.path) path.push_back(point(w, 3));
    vehicles.push_back({{"id", v.id},
                        {"position", point(v.position, 3)},
                        {"status", sim::to_string(v.status)},
                        {"event", v.event},
                        {"path", std::move(path)},
                        {"distance_flown", rounded(v.distance_flown)}});
  }
  json events = json::array();
  for (const auto& e : frame.events) events.push_back(event_json(e, dims));
  json doc{{"type", "state"},
           {"generation", frame.generation},
           {"time", rounded(frame.time)},
           {"paused", frame.paused},
           {"speed", frame.speed},
           {"finished", frame.finished},
           {"vehicles", std::move(vehicles)},
           {"events", std::move(events)},
           {"metrics", metrics_json(frame.metrics)}};
  if (!frame.error.empty()) doc["error"] = frame.error;
  return doc;
}

json scenario_description_json(const Scenario& scenario) {
  const Grid& grid = scenario.grid;
  const int dims = scenario.domain.dims;
  const auto slice = map_slice(scenario);

  // phi_{m,j} = rate_m w_j / sum_j w_j (scenario.md, "Discretisation"), summed over the demand entries.
  std::vector<double> demand(slice.size(), 0.0);
  for (const auto& entry : scenario.demand) {
    double total = 0.0;
    for (std::size_t c = 0; c < grid.size(); ++c)
      if (!grid.blocked(c)) total += entry.density.at(grid.centre(c), dims);
    if (!(total > 0.0)) continue;
    for (std::size_t s = 0; s < slice.size(); ++s)
      if (!grid.blocked(slice[s])) demand[s] += entry.rate * entry.density.at(grid.centre(slice[s]), dims) / total;
  }
  const double peak = demand.empty() ? 0.0 : *std::max_element(demand.begin(), demand.end());
  std::string bytes(slice.size(), '\0');
  for (std::size_t s = 0; s < slice.size(); ++s)
    bytes[s] = static_cast<char>(peak > 0.0 ? static_cast<int>(std::lround(255.0 * demand[s] / peak)) : 0);

  std::vector<std::int32_t> blocked(slice.size());
  for (std::size_t s = 0; s < slice.size(); ++s) blocked[s] = grid.blocked(slice[s]) ? 1 : 0;

  json obstacles = json::array();
  for (const auto& box : scenario.domain.obstacles)
    obstacles.push_back({rounded(box.min.x()), rounded(dims > 1 ? box.min.y() : 0.0), rounded(box.max.x()),
                         rounded(dims > 1 ? box.max.y() : 0.0)});
  json vehicles = json::array();
  for (const auto& v : scenario.vehicles) vehicles.push_back(v.id);

  return json{{"type", "scenario"},
              {"name", scenario.name},
              {"source", scenario.source},
              {"dims", dims},
              {"lo", {rounded(grid.lo()[0]), rounded(grid.lo()[1])}},
              {"hi", {rounded(grid.hi()[0]), rounded(grid.hi()[1])}},
              {"cells", {grid.cells()[0], grid.cells()[1]}},
              {"altitude", rounded(scenario.domain.altitude)},
              {"levels", scenario.max_uavs()},
              {"fleet", static_cast<int>(scenario.vehicles.size())},
              {"vehicles", std::move(vehicles)},
              {"obstacles", std::move(obstacles)},
              {"blocked", run_length_encode(blocked)},
              {"demand", base64_encode(bytes)},
              {"demand_peak", rounded(peak)}};
}

}  // namespace ef::server
