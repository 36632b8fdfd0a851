// The Individual Systems in the mission's own process (fleet_link.hpp): every UAV's Individual System,
// the safety filter across the fleet in one call (the batched form of each UAV's own filter, the same
// result: tests/avoidance/vehicle_filter_test.cpp), and the fleet's physics four vehicles at a time.
// The path followers, the filter's last step (safety_filter.hpp) and the flight stacks run on the process's
// pool (core/parallel.hpp), the fleet cut into contiguous runs of vehicles, the flight stacks each run
// through the whole control period at once (step_period): within a period a vehicle's step reads only its
// own state and its period's set-point and writes only itself, and a follower only its own UAV, so the
// result is the same on any number of threads (tests/sim/threads_test.cpp).
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "core/free_space.hpp"
#include "core/scenario.hpp"
#include "individual/avoidance/safety_filter.hpp"
#include "individual/individual_system.hpp"
#include "individual/planning/flight_path.hpp"
#include "sim/fleet_link.hpp"
#include "vehicle/mixer_batch.hpp"
#include "vehicle/quadcopter_batch.hpp"

namespace ef::sim {

// The fleet's threads for a `threads` option of 0: every hardware thread for fleets of kPooledFleet
// UAVs or more, one below. Measured on this project's two-core machine (docs/mission.md, "Threads"): the
// pool's second thread makes 100 UAVs slower (bench_mission Mission100/3600: 54.1 s on one thread,
// 63.6 s on two), breaks even at 300 (4.59 and 4.50 s for 60 simulated seconds) and pays at 1000
// (Mission1000/20: 7.35 and 5.05 s). Any number gives the same result.
inline constexpr std::size_t kPooledFleet = 400;
int fleet_threads(int requested, std::size_t vehicles);

class LocalFleet final : public FleetLink {
 public:
  // `avoidance`: the filter's configuration (the scenario's, with its fault margin).
  // `threads`: how many threads step the flight stacks (0: fleet_threads decides); any number flies the
  // same mission, bit for bit.
  LocalFleet(const Scenario& scenario, std::shared_ptr<const FreeSpace> space,
             const avoidance::AvoidanceConfig& avoidance, int threads = 1);

  std::size_t size() const override { return uavs_.size(); }
  const std::string& id(std::size_t v) const override { return uavs_[v].id(); }
  VehicleState state(std::size_t v) const override { return uavs_[v].state(); }
  bool airborne(std::size_t v) const override { return uavs_[v].airborne(); }
  bool landing_or_landed(std::size_t v) const override { return uavs_[v].landing_or_landed(); }
  bool link_up(std::size_t v) const override { return uavs_[v].link_up(); }
  control::SupervisorVerdict verdict(std::size_t v) const override { return uavs_[v].supervisor().verdict(); }
  bool degraded(std::size_t v) const override { return uavs_[v].supervisor().degraded(); }
  bool has_goal(std::size_t v) const override { return uavs_[v].has_goal(); }
  Goal goal(std::size_t v) const override { return uavs_[v].goal(); }
  std::vector<Vec3> remaining_path(std::size_t v) const override { return uavs_[v].remaining_path(); }
  double distance_to_goal(std::size_t v) const override { return uavs_[v].distance_to_goal(); }
  int planning_failures(std::size_t v) const override { return uavs_[v].planning_failures(); }

  std::optional<GoalOutcome> set_goal(const Goal& goal) override;
  void land(std::size_t v) override { uavs_[v].land(); }
  void restart(std::size_t v, double altitude_z) override { uavs_[v].restart(altitude_z); }
  void set_link(std::size_t v, bool up) override { uavs_[v].set_link(up); }
  void set_rotor_efficiency(std::size_t v, int rotor, double efficiency) override {
    uavs_[v].set_rotor_efficiency(rotor, efficiency);
  }

  void begin_period(double t, PeriodReport& report) override;
  void step() override { step_period(1, flying_, nullptr); }
  void step_period(int count, const std::vector<std::size_t>& flying, std::vector<Vec3>* positions) override;
  Vec3 position(std::size_t v) const override { return uavs_[v].state().position; }
  LinkTimes times() const override { return times_; }

 private:
  std::vector<individual::IndividualSystem> uavs_;
  planning::GridFlightPlanner planner_;
  int threads_;  // fleet_threads() of the requested count: the filter's and step()'s
  avoidance::SafetyFilter filter_;
  // One period's fleet, and one step's batch of physics, kept to spare the allocations.
  std::vector<std::size_t> flying_;
  std::vector<VehicleState> states_;
  std::vector<Setpoint> setpoints_, unfiltered_;
  std::vector<std::uint8_t> passive_;  // per flying UAV: it ignores its set-point (landing, say)
  std::vector<int> ids_;               // per flying UAV: its vehicle index (the filter's tie-breaks)
  std::vector<Vec3> commands_;         // per flying UAV: what its position loop commands now
  // Per vehicle: the velocity its last filtered set-point commands, while it flies them (not landing).
  std::vector<std::optional<Vec3>> last_command_;
  // One step's batch of physics per part of the fleet (step()): each part's own, so that parts can run
  // at the same time.
  struct Batch {
    std::vector<std::size_t> vehicles;
    std::vector<vehicle::Quadcopter*> quads;
    std::vector<const vehicle::RotorVector*> commands;
    std::vector<const vehicle::Quadcopter*> mixing;  // the vehicles whose control loop ran, to be mixed
    std::vector<const vehicle::Wrench*> wrenches;
    std::vector<vehicle::MixerOutput*> mixes;
  };
  void step_part(std::size_t begin, std::size_t end, Batch& batch);
  std::vector<Batch> batches_;
  LinkTimes times_;
};

// The free space the mission's vehicles keep their wall clearance in, and the safety filter's
// configuration (the scenario's vehicle, with its fault margin): what every fleet is built with.
std::shared_ptr<const FreeSpace> mission_space(const Scenario& scenario);
avoidance::AvoidanceConfig mission_avoidance(const Scenario& scenario);

// The scenario's vehicles' ids and starts (flight coordinates), in order.
std::vector<std::string> vehicle_ids(const Scenario& scenario);
std::vector<Vec3> vehicle_starts(const Scenario& scenario);

// The Individual Systems' configuration for a scenario's vehicles (faults, walls and altitude included),
// shared by both fleets.
individual::IndividualConfig fleet_individual_config(const Scenario& scenario, std::shared_ptr<const FreeSpace> space);

}  // namespace ef::sim
