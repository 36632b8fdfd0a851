// Example 3: one UAV's Individual System (paper Fig. 4) flying its scenario's reference path over the
// full quadcopter dynamics: the path follower gives a set-point at 100 Hz, the flight stack (PID cascade,
// mixer, rigid body) steps at 1 kHz. Usage: 03_fly_a_path [SCENARIO with `paths`]
#include <fmt/format.h>

#include <algorithm>

#include "scenario/load_scenario.hpp"
#include "individual/following/path_follower.hpp"
#include "individual/individual_system.hpp"

int main(int argc, char** argv) {
  const ef::Scenario scenario =
      ef::load_scenario(argc > 1 ? argv[1] : EVENTFLEET_SOURCE_DIR "/scenarios/paper-fig10.yaml");
  const ef::PathSpec& reference = scenario.paths.at(0);

  const std::vector<ef::Vec3> waypoints = ef::following::flight_path(reference);  // laps unrolled
  ef::individual::IndividualSystem uav(0, reference.vehicle, ef::individual::individual_config(scenario.vehicle),
                                       waypoints.front());
  uav.follow(waypoints);

  ef::Setpoint setpoint;
  double max_error = 0.0;
  for (long step = 0; !uav.path_finished() && step < 120'000; ++step) {  // at most 120 s of flight
    if (step % 10 == 0) {  // 100 Hz: path following, then the cross-track error against the reference
      setpoint = uav.control();
      max_error = std::max(max_error, ef::following::cross_track_error(reference.polyline, reference.closed,
                                                                       uav.state().position));
    }
    uav.step(setpoint);  // 1 ms of controllers and dynamics
  }
  const double end_distance = (uav.state().position - waypoints.back()).norm();
  fmt::print("{} flew its path in {:.2f} s: max cross-track error {:.3f} m, {:.3f} m from the end\n",
             uav.id(), uav.state().time, max_error, end_distance);
  return uav.path_finished() && max_error < 0.5 ? 0 : 1;
}
