// Example 4: the whole mission (paper Fig. 1): the Group System covers the domain and dispatches UAVs to
// events, every UAV flies its Individual System. An event submitted from outside, as a ground station
// would. Usage: 04_run_a_mission [SCENARIO]
#include <fmt/format.h>

#include "scenario/load_scenario.hpp"
#include "group/coverage/coverage_problem.hpp"
#include "sim/mission.hpp"

int main(int argc, char** argv) {
  const ef::Scenario scenario =
      ef::load_scenario(argc > 1 ? argv[1] : EVENTFLEET_SOURCE_DIR "/scenarios/paper-fig8.yaml");
  ef::sim::MissionOptions options;
  options.duration = 30.0;  // simulated seconds: a short look at a possibly long scenario
  options.record_trajectory = false;
  ef::sim::Mission mission(scenario, options);

  mission.advance(5.0);  // the UAVs spread to their coverage positions
  // One event needing one UAV, three quarters of the way across the domain (domain coordinates), moved
  // out of any obstacle (an event in a blocked cell is rejected: submit_event throws ef::InputError).
  const ef::Domain& domain = scenario.domain;
  const ef::Vec3 where = ef::coverage::project_to_free_space(
      scenario.grid, ef::Vec3(0.25 * domain.lo[0] + 0.75 * domain.hi[0], 0.25 * domain.lo[1] + 0.75 * domain.hi[1],
                              0.25 * domain.lo[2] + 0.75 * domain.hi[2]));
  const int event = mission.submit_event(where, 1);
  while (!mission.finished()) mission.advance(1.0);

  const ef::sim::EventView submitted = mission.events().at(event);  // ids count events in order
  const ef::sim::MissionMetrics metrics = mission.metrics();
  fmt::print("t = {:.1f} s: {} events, {} served, mean waiting time {:.2f} s, min separation {:.3f} m\n",
             mission.time(), metrics.generated, metrics.served, metrics.mean_waiting_time, metrics.min_separation);
  fmt::print("event {} at ({:.2f}, {:.2f}): {}\n", event, where[0], where[1],
             submitted.waiting_time ? fmt::format("served after {:.2f} s", *submitted.waiting_time) : "not served");
  return submitted.waiting_time ? 0 : 1;
}
