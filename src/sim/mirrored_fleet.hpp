// The Individual Systems elsewhere (fleet_link.hpp): the Group System's side keeps a mirror of each UAV,
// as of its last report, queues the commands, and trades them for the UAVs' accounts once a control
// period (`exchange`: in memory in node_fleet.hpp, over DDS in bridge/remote_fleet.hpp). The accounts
// hold each UAV's position after every 1 ms step, which step() plays back.
#pragma once

#include <string>
#include <vector>

#include "sim/fleet_link.hpp"
#include "sim/vehicle_node.hpp"

namespace ef::sim {

class MirroredFleet : public FleetLink {
 public:
  // `ids` and `starts` (flight coordinates): the scenario's vehicles; `steps_per_period`: the physics steps
  // in one control period.
  MirroredFleet(std::vector<std::string> ids, const std::vector<Vec3>& starts, int steps_per_period);

  std::size_t size() const override { return mirror_.size(); }
  const std::string& id(std::size_t v) const override { return ids_[v]; }
  VehicleState state(std::size_t v) const override { return mirror_[v].state; }
  bool airborne(std::size_t v) const override { return mirror_[v].airborne; }
  bool landing_or_landed(std::size_t v) const override { return mirror_[v].landing_or_landed; }
  bool link_up(std::size_t v) const override { return mirror_[v].link_up; }
  control::SupervisorVerdict verdict(std::size_t v) const override { return mirror_[v].verdict; }
  bool degraded(std::size_t v) const override { return mirror_[v].degraded; }
  bool has_goal(std::size_t v) const override { return mirror_[v].has_goal; }
  Goal goal(std::size_t v) const override { return mirror_[v].goal; }
  std::vector<Vec3> remaining_path(std::size_t v) const override { return mirror_[v].path; }
  double distance_to_goal(std::size_t v) const override { return mirror_[v].distance_to_goal; }
  int planning_failures(std::size_t v) const override { return mirror_[v].planning_failures; }

  std::optional<GoalOutcome> set_goal(const Goal& goal) override;
  void land(std::size_t v) override;
  void restart(std::size_t v, double altitude_z) override;
  void set_link(std::size_t v, bool up) override;
  void set_rotor_efficiency(std::size_t v, int rotor, double efficiency) override;

  void begin_period(double t, PeriodReport& report) override;
  void step() override;
  Vec3 position(std::size_t v) const override;
  LinkTimes times() const override { return {}; }

 protected:
  // The period starting at time t: deliver `commands` (in order) and return every UAV's account, in
  // vehicle order.
  virtual std::vector<PeriodAccount> exchange(double t, const std::vector<VehicleCommand>& commands) = 0;
  int steps_per_period() const { return steps_per_period_; }
  // What a UAV reports before the first period.
  void set_mirror(std::size_t v, VehicleStatusReport status) { mirror_.at(v) = std::move(status); }
  const VehicleStatusReport& mirror(std::size_t v) const { return mirror_.at(v); }
  void queue(const VehicleCommand& command) { queued_.push_back(command); }

 private:
  std::vector<std::string> ids_;
  std::vector<VehicleStatusReport> mirror_;
  std::vector<VehicleCommand> queued_;
  std::vector<PeriodAccount> accounts_;  // the current period's
  int steps_per_period_;
  int step_ = 0;  // steps played back in the current period
};

}  // namespace ef::sim
