// The campaign's invariants, judged from a mission's outputs only (events, metrics, the 50 Hz trajectory)
// and the scenario, never from the mission's own bookkeeping where an independent check is possible.
// Each check returns the violations it found; an empty list is a pass.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/scenario.hpp"
#include "sim/mission.hpp"

namespace ef::campaign {

// What a mission left behind, copied out of ef::sim::Mission (so a test can doctor it).
struct MissionOutput {
  std::vector<sim::EventView> events;
  sim::MissionMetrics metrics;
  std::vector<sim::TrajectorySample> trajectory;
  bool finished = false;   // Mission::finished() after the run
  double end_time = 0.0;   // Mission::time() after the run
  double wall_seconds = 0.0;
};

struct Violation {
  std::string invariant;  // a short, stable name: "accounting", "separation", ...
  std::string detail;     // what broke, with times and vehicles
};

// generated = served + unserved (the metrics agree with the events), every unserved event has a reason,
// an open event at the end says the mission ended, and nothing is rejected that could have been served.
std::vector<Violation> check_accounting(const Scenario& sc, const MissionOutput& out);

// At time + waiting_time, m distinct vehicles of the event (not failed by then) are within
// slot_radius(m) + separation + arrival_radius (+ tolerance) of its position (nearest trajectory sample).
std::vector<Violation> check_arrivals(const Scenario& sc, const MissionOutput& out);

// The closest pair of airborne vehicles over the whole trajectory.
struct Closest {
  double distance = 1e300;
  double time = 0.0;
  int a = -1, b = -1;
  int violations = 0;  // samples (pairs) below the separation
};
Closest closest_pair(const Scenario& sc, const MissionOutput& out);
// No sample has two airborne vehicles (not failed by then) closer than vehicle.separation.
std::vector<Violation> check_separation(const Scenario& sc, const MissionOutput& out);

// No sample lies outside the domain's bounds (x, y) or strictly inside an obstacle box.
std::vector<Violation> check_bounds(const Scenario& sc, const MissionOutput& out);

// The mission finished by its duration, within the wall-clock budget.
std::vector<Violation> check_liveness(const Scenario& sc, const MissionOutput& out, double wall_budget_seconds);

// Two runs of one seed agree exactly (metrics but the real-time factor, and every event field).
std::vector<Violation> check_same(const MissionOutput& first, const MissionOutput& second);

// First come, first served, reported only: pairs of served events with the same m where the later one
// (appearing while the earlier one waited) was served strictly before the earlier one, and the earlier
// one's slots crowded nothing (no other event, wall or obstacle within reach of its ring).
struct FcfsReport {
  int pairs = 0;       // (earlier, later) pairs considered
  int inversions = 0;  // of them, the later served first
};
FcfsReport fcfs(const Scenario& sc, const MissionOutput& out);

// The radius of the ring of m slots that keeps them `separation` apart (cli.md), recomputed here.
double ring_radius(int uavs, double separation);
// The time at which vehicle `index` fails by the scenario's failures, or +infinity.
double failure_time(const Scenario& sc, int index);

}  // namespace ef::campaign
