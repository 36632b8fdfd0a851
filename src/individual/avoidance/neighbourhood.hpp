// The vehicles one avoidance call sees, by index: the whole fleet (the batched SafetyFilter) or one vehicle
// and the messages of its neighbours (vehicle_filter.hpp: index 0 is the vehicle itself). Every layer reads
// them through this view, so that both entry points run the same arithmetic and agree bit for bit.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "core/free_space.hpp"
#include "core/messages.hpp"
#include "individual/avoidance/avoidance_config.hpp"

namespace ef::avoidance {

struct Neighbourhood {
  std::span<const VehicleState> states;  // measured
  std::span<const Vec3> positions;       // states[k].position, packed (the grid and the barrier read them)
  std::span<const Setpoint> references;  // the set-points as given: layer 1 reads them while they change
  std::span<const Vec3> nominal;         // commanded_velocity() of each reference
  // The velocity each vehicle's position loop commands now: its last filtered set-point's (empty: the
  // measured velocities stand in). The barrier credits a neighbour with it (barrier.cpp).
  std::span<const Vec3> commands;
  std::span<const std::uint8_t> passive;  // empty: none; non-zero: ignores its set-point (landing, say)
  std::span<const int> ids;              // distinct: every tie-break is on them, never on an index
  std::span<const double> authority;     // layer 1's share of each vehicle's passes (pass_authority)
  std::span<const double> speed_scale;   // layer 1's braking of each vehicle (pass_speed_scale)
  const FreeSpace* space = nullptr;      // the walls every vehicle keeps its clearance from (none: open)

  bool is_passive(std::size_t k) const { return !passive.empty() && passive[k] != 0; }
  const Vec3& command(std::size_t k) const { return commands.empty() ? states[k].velocity : commands[k]; }
  bool walled() const { return space != nullptr && space->bounded(); }
};

// The velocity the position loop will command for a set-point: v = v_sp + (k_p / k_d)(p_sp - p).
inline Vec3 commanded_velocity(const AvoidanceConfig& c, const VehicleState& state, const Setpoint& setpoint) {
  return setpoint.velocity + c.position_gain * (setpoint.position - state.position) +
         c.acceleration_gain * setpoint.acceleration;
}

}  // namespace ef::avoidance
