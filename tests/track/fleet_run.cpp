// Flying and judging a fleet for the swap and crossing tests (fleet_run.hpp).
#include "fleet_run.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "sim/tracking.hpp"

namespace ef::track_tests {

std::string FleetRun::late_list() const {
  std::string out;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const double limit = 3.0 * straight_line_time[i];
    if (arrival_time[i] >= 0.0 && arrival_time[i] <= limit) continue;
    if (!out.empty()) out += ", ";
    out += arrival_time[i] < 0.0 ? fmt::format("{} never (3x {:.3f} s)", ids[i], limit)
                                 : fmt::format("{} at {:.3f} s (3x {:.3f} s)", ids[i], arrival_time[i], limit);
  }
  return out;
}

FleetRun fly_fleet(const Scenario& scenario, bool avoidance, double limit_factor, double sample_rate) {
  FleetRun run;
  run.vehicles = static_cast<int>(scenario.paths.size());
  double longest = 0.0;
  for (const auto& path : scenario.paths) {
    if (path.closed) throw std::invalid_argument("fly_fleet: open paths only");
    double length = 0.0;
    for (std::size_t k = 1; k < path.polyline.size(); ++k) length += (path.polyline[k] - path.polyline[k - 1]).norm();
    run.ids.push_back(path.vehicle);
    run.straight_line_time.push_back(length / scenario.vehicle.max_speed);
    longest = std::max(longest, run.straight_line_time.back());
  }
  run.bound = 3.0 * longest;

  sim::TrackOptions options;
  options.avoidance = avoidance;
  options.sample_rate = sample_rate;  // 1000: every 1 ms step (control::FlightStack::step_seconds)
  options.time_limit = limit_factor * longest;
  const sim::TrackResult result = sim::simulate_track(scenario, options);
  run.min_separation = result.min_separation;
  run.violation_steps = result.separation_violations;
  run.duration = result.duration;
  run.all_at_goals = std::all_of(result.vehicles.begin(), result.vehicles.end(), [](const auto& v) { return v.completed; });

  const double radius = scenario.vehicle.arrival_radius;
  run.arrival_time.assign(scenario.paths.size(), -1.0);
  for (std::size_t k = 0; k < result.times.size(); ++k)
    for (std::size_t i = 0; i < scenario.paths.size(); ++i)
      if (run.arrival_time[i] < 0.0 && (result.positions[k][i] - scenario.paths[i].polyline.back()).norm() <= radius)
        run.arrival_time[i] = result.times[k];
  for (std::size_t i = 0; i < scenario.paths.size(); ++i)
    if (run.arrival_time[i] < 0.0 || run.arrival_time[i] > 3.0 * run.straight_line_time[i]) ++run.late;
  return run;
}

double nearest_rank(std::vector<double> values, double q) {
  if (values.empty()) throw std::invalid_argument("nearest_rank: no values");
  std::sort(values.begin(), values.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size())));
  return values[rank == 0 ? 0 : std::min(rank, values.size()) - 1];
}

}  // namespace ef::track_tests
