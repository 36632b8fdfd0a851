// The random crossings of crossing_generator.hpp, drawn through ef::Rng (SplitMix64: the same on every
// platform).
#include "crossing_generator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/rng.hpp"

namespace ef::track_tests {

namespace {

constexpr double kAltitude = 1.0;
constexpr double kClearance = 0.1;  // m beyond the separation between two starts, or two goals
constexpr int kAttempts = 100000;

double millimetres(double x) { return std::round(x * 1000.0) / 1000.0; }

}  // namespace

int crossing_fleet_size(std::uint64_t seed) { return 2 + static_cast<int>((seed - 1) % 19); }

double crossing_side(int vehicles) { return std::max(4.0, 2.0 * std::sqrt(static_cast<double>(vehicles))); }

Scenario crossing_scenario(std::uint64_t seed) {
  const int n = crossing_fleet_size(seed);
  const double side = crossing_side(n);
  Scenario scenario;
  scenario.name = fmt::format("crossing-seed-{}", seed);
  scenario.source = fmt::format("random crossing, seed {} (N = {})", seed, n);
  const double spacing = scenario.vehicle.separation + kClearance;
  Rng rng = Rng(seed).split(0x43524f5353ull);  // "CROSS"
  auto draw = [&] { return Vec3(millimetres(rng.uniform(0.0, side)), millimetres(rng.uniform(0.0, side)), kAltitude); };
  auto clear_of = [&](const Vec3& p, const std::vector<Vec3>& others) {
    return std::all_of(others.begin(), others.end(), [&](const Vec3& q) { return (p - q).norm() >= spacing; });
  };
  std::vector<Vec3> starts, goals;
  for (int i = 0; i < n; ++i) {
    Vec3 s;
    int attempt = 0;
    do s = draw();
    while (!clear_of(s, starts) && ++attempt < kAttempts);
    Vec3 g;
    do g = draw();
    while ((!clear_of(g, goals) || (g - s).norm() < side / 2) && ++attempt < kAttempts);
    if (attempt >= kAttempts) throw std::runtime_error(scenario.source + ": no room for the starts and goals");
    starts.push_back(s);
    goals.push_back(g);
    PathSpec path;
    path.vehicle = fmt::format("uav{}", i);
    path.waypoints = {s, g};
    path.polyline = path.waypoints;
    scenario.paths.push_back(path);
  }
  return scenario;
}

}  // namespace ef::track_tests
