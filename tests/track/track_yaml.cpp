// Scenario YAML (shared/spec/scenario.md, version 1) for the fleets of the swap and crossing tests.
#include "track_yaml.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace ef::track_tests {

namespace {

// fmt's "{}" for a double is the shortest decimal that converts back to the same value (and strtod,
// which the loader uses, rounds correctly), so the file holds exactly the doubles of the run.
std::string num(double x) { return fmt::format("{}", x == 0.0 ? 0.0 : x); }

}  // namespace

std::string track_yaml(const Scenario& scenario, std::string_view comment) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  double lo[2] = {inf, inf}, hi[2] = {-inf, -inf};
  for (const auto& path : scenario.paths) {
    if (path.closed) throw std::invalid_argument("track_yaml: only open waypoint paths are written");
    for (const Vec3& p : path.polyline)
      for (int k = 0; k < 2; ++k) {
        lo[k] = std::min(lo[k], p[k]);
        hi[k] = std::max(hi[k], p[k]);
      }
  }
  if (scenario.paths.empty()) throw std::invalid_argument("track_yaml: the scenario has no paths");
  std::string out;
  std::size_t begin = 0;
  while (begin < comment.size()) {
    const std::size_t end = std::min(comment.find('\n', begin), comment.size());
    out += fmt::format("# {}\n", comment.substr(begin, end - begin));
    begin = end + 1;
  }
  out += "version: 1\n";
  out += fmt::format("name: {}\n", scenario.name.empty() ? "track-fleet" : scenario.name);
  const double x0 = std::floor(lo[0] - 1.0), x1 = std::ceil(hi[0] + 1.0);
  const double y0 = std::floor(lo[1] - 1.0), y1 = std::ceil(hi[1] + 1.0);
  const double altitude = scenario.paths.front().polyline.front().z();
  out += "domain:\n";
  out += fmt::format("  bounds: [[{}, {}], [{}, {}]]\n", num(x0), num(x1), num(y0), num(y1));
  out += fmt::format("  cells: [{}, {}]\n", static_cast<int>(std::lround((x1 - x0) * 10)), static_cast<int>(std::lround((y1 - y0) * 10)));
  out += fmt::format("  altitude: {}\n", num(altitude));
  out += "demand:\n  - {uavs: 1, rate: 1.0, density: uniform}\n";
  out += "fleet:\n  vehicles:\n";
  for (const auto& path : scenario.paths) {
    const Vec3& s = path.polyline.front();
    out += fmt::format("    - {{id: {}, start: [{}, {}]}}\n", path.vehicle, num(s.x()), num(s.y()));
  }
  const VehicleConfig& v = scenario.vehicle;
  out += "vehicle:\n";
  out += fmt::format("  model: {}\n", v.model);
  out += fmt::format("  layout: {}\n", v.layout == RotorLayout::x ? "x" : "plus");
  out += fmt::format("  separation: {}\n", num(v.separation));
  out += fmt::format("  max_speed: {}\n", num(v.max_speed));
  out += fmt::format("  min_speed: {}\n", num(v.min_speed));
  out += fmt::format("  curvature_gain: {}\n", num(v.curvature_gain));
  out += fmt::format("  switch_distance: {}\n", num(v.switch_distance));
  out += fmt::format("  arrival_radius: {}\n", num(v.arrival_radius));
  out += "paths:\n";
  for (const auto& path : scenario.paths) {
    out += fmt::format("  - vehicle: {}\n    waypoints: [", path.vehicle);
    for (std::size_t k = 0; k < path.polyline.size(); ++k) {
      const Vec3& p = path.polyline[k];
      out += fmt::format("{}[{}, {}, {}]", k ? ", " : "", num(p.x()), num(p.y()), num(p.z()));
    }
    out += "]\n";
  }
  return out;
}

}  // namespace ef::track_tests
