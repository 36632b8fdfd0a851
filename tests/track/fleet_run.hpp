// One fleet flown through sim::simulate_track (what `eventfleet track` runs) and judged as the swap and
// crossing tests judge it: the separation at the physics rate and each UAV's arrival against three times
// its straight-line time.
//
// What simulate_track measures: `min_separation` is the smallest centre-to-centre distance over every
// 1 ms step (the physics rate of the flight stack); `separation_violations` counts recorded samples only
// (100 Hz by default). Here the samples are recorded at 1 kHz, so the count is of 1 ms steps with a pair
// closer than vehicle.separation, and each UAV's arrival time is resolved to 1 ms (a lower `sample_rate`
// coarsens both, never `min_separation`; recording every step doubles the run's cost).
#pragma once

#include <string>
#include <vector>

#include "core/scenario.hpp"

namespace ef::track_tests {

struct FleetRun {
  int vehicles = 0;
  double min_separation = 0.0;  // m, over every 1 ms step
  int violation_steps = 0;      // recorded samples (1 ms steps at 1 kHz) with a pair closer than the separation
  std::vector<std::string> ids;
  std::vector<double> straight_line_time;  // s: |goal - start| along the path / vehicle.max_speed
  std::vector<double> arrival_time;        // s: first time within arrival_radius of the goal; -1 if never
  int late = 0;                            // UAVs not at their goal within 3x their straight-line time
  double bound = 0.0;                      // s: 3x the longest straight-line time
  bool all_at_goals = false;               // all within arrival_radius of their goals when the run ended
  double duration = 0.0;                   // s: until all were at their goals together, or the time limit
  // "uav3 at 12.345 s (3x 9.000 s), uav7 never (3x 8.1 s)": the late UAVs.
  std::string late_list() const;
};

// Flies `scenario` (open paths) with the avoidance on or off, for `limit_factor` times the longest
// straight-line time (>= 3 to judge the 3x bound; more shows how late a late UAV is).
FleetRun fly_fleet(const Scenario& scenario, bool avoidance, double limit_factor, double sample_rate = 1000.0);

// The q-quantile (0 <= q <= 1) of `values` by the nearest-rank method: the ceil(q n)-th smallest (the
// smallest for q = 0). NIST/SEMATECH e-Handbook of Statistical Methods, 7.2.6.2, "Percentiles".
double nearest_rank(std::vector<double> values, double q);

}  // namespace ef::track_tests
