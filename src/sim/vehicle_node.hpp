// One UAV on the mission's clock, alone (fleet_link.hpp's other side, when each UAV is its own process):
// its Individual System and planner, the commands of the Group System's side, and one control period of
// its own from its neighbours' messages: its path follower, its collision avoidance (vehicle_filter.hpp,
// bit for bit the batched filter's result for it), its arrival report, and its flight stack's 1 ms steps.
// It knows nothing of any transport: bridge/ carries its messages over DDS, node_fleet.hpp in memory.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "core/free_space.hpp"
#include "core/scenario.hpp"
#include "individual/avoidance/avoidance_config.hpp"
#include "individual/avoidance/vehicle_filter.hpp"
#include "individual/individual_system.hpp"
#include "individual/planning/flight_path.hpp"
#include "sim/fleet_link.hpp"

namespace ef::sim {

// One command of the Group System's side to one UAV (FleetLink's commands as a value).
struct VehicleCommand {
  // place: a restarted UAV process's vehicle, put hovering where the one before it was (goal.position):
  // its take-off back into service (bridge/remote_fleet.hpp).
  enum class Kind : std::uint8_t { goal, land, restart, link, rotor, place };
  Kind kind = Kind::goal;
  int vehicle = -1;
  Goal goal;           // Kind::goal
  double value = 0.0;  // restart: the altitude (z); rotor: the efficiency
  int rotor = 0;       // rotor: which (1-4)
  bool up = true;      // link
};

// What the Group System's side reads of a UAV (FleetLink's reads as a value).
struct VehicleStatusReport {
  VehicleState state;  // the true state
  bool airborne = true, landing_or_landed = false, link_up = true, degraded = false;
  control::SupervisorVerdict verdict = control::SupervisorVerdict::nominal;
  bool has_goal = false;
  Goal goal;
  double distance_to_goal = 0.0;
  int planning_failures = 0;
  std::vector<Vec3> path;  // the waypoints still to fly
};

// One UAV's account of one control period.
struct PeriodAccount {
  std::vector<GoalOutcome> goals;  // the outcomes of the period's goal commands
  bool flying = false;             // airborne at the period's start: it took part
  bool changed = false;            // its safety filter changed its set-point
  std::optional<Arrival> arrival;
  std::vector<Vec3> steps;         // its true position after each 1 ms step
  VehicleStatusReport status;      // at the period's end
};

class VehicleNode {
 public:
  // `avoidance`: the filter's configuration (the scenario's, with its fault margin).
  VehicleNode(const Scenario& scenario, std::size_t vehicle, std::shared_ptr<const FreeSpace> space,
              const avoidance::AvoidanceConfig& avoidance, bool external = false);

  std::size_t vehicle() const { return vehicle_; }
  const std::string& id() const { return uav_.id(); }

  // A command for the coming period (in the order the Group System's side sent them).
  void apply(const VehicleCommand& command);
  // The period's first half: its message to the others (nullopt: not airborne, it sits the period out).
  std::optional<avoidance::NeighbourMessage> begin_period();
  // The rest: with the messages of every vehicle flying this period (its own among them, any order), its
  // filtered set-point, its arrival at time t, then `steps` steps of its flight stack.
  PeriodAccount finish_period(double t, std::span<const avoidance::NeighbourMessage> fleet, int steps);
  VehicleStatusReport status() const;

  // Alone (its fail-safe when the ground is silent: bridge/uav_process.hpp): holds where it is, and flies
  // a period with no neighbours' messages (the walls still bound it).
  void hold();
  PeriodAccount fly_alone(double t, int steps);

  // A vehicle flown by its own flight controller (individual/external_vehicle.hpp; `external` in the
  // constructor): its pose as measured at `stamp`, for the period starting at mission time `t` (call it
  // before begin_period), and the set-point to send it once the period is finished (none: send nothing).
  // Its steps in the period's account are its measured positions, from the last period's to this one's in
  // equal parts: no finer truth is known of a real vehicle.
  void observe(const Vec3& position, const Eigen::Matrix3d& attitude, double stamp, double t);
  const std::optional<Setpoint>& external_command() const { return uav_.external_command(); }

 private:
  std::size_t vehicle_;
  individual::IndividualConfig config_;
  individual::IndividualSystem uav_;
  planning::GridFlightPlanner planner_;
  std::shared_ptr<const FreeSpace> space_;
  avoidance::AvoidanceConfig avoidance_;
  std::vector<GoalOutcome> outcomes_;  // this period's goals
  std::optional<Vec3> last_command_;   // the velocity its last filtered set-point commands
  std::optional<avoidance::NeighbourMessage> message_;
  Setpoint reference_;
  Vec3 observed_ = Vec3::Zero();  // an external vehicle's position at the last period's start
  // Scratch: the fleet's messages in id order, and each one's neighbours.
  std::vector<avoidance::NeighbourMessage> fleet_, others_;
};

}  // namespace ef::sim
