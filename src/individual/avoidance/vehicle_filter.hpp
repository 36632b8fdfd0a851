// Collision avoidance for one vehicle from its neighbours' messages (docs/avoidance.md): what each UAV runs
// by itself when the fleet is one process per UAV over a middleware. Every tie-break is on vehicle ids.
//
// Layer 1's crowd handover makes it three steps, each a value a vehicle computes from its neighbours'
// messages and publishes for the next step:
//   1. vehicle_authority: from the references (layer 1's share of the vehicle's passes);
//   2. vehicle_speed_scale: from the references and the authorities (layer 1's braking; a neighbour's
//      braking depends on the authorities of *its* neighbours, two hops away, so it is published too);
//   3. filter_vehicle: from the measured states, the references, the authorities and the speed scales.
// With the messages of every vehicle the fleet-wide reach covers (the same reach: its maxima are taken over
// the messages), the result is bit for bit the batched SafetyFilter's (tests/avoidance/vehicle_filter_test.cpp).
#pragma once

#include <cstddef>
#include <optional>
#include <span>

#include "core/messages.hpp"
#include "individual/avoidance/avoidance_config.hpp"
#include "individual/avoidance/neighbourhood.hpp"
#include "individual/avoidance/passing.hpp"

namespace ef::avoidance {

// What one vehicle publishes for its neighbours' filters (and passes for itself as `self`).
struct NeighbourMessage {
  int id = -1;            // distinct across the fleet
  VehicleState state;     // measured
  Setpoint reference;     // its set-point before the filter (the path follower's)
  bool passive = false;   // it ignores its set-point (landing, say): its neighbours answer for it
  double authority = 1.0;    // step 1's result (read by steps 2 and 3)
  double speed_scale = 1.0;  // step 2's result (read by step 3)
  // The velocity its position loop commands now (its last filtered set-point's); without one its measured
  // velocity stands in.
  std::optional<Vec3> command;
};

// Step 1: layer 1's authority of `self`, 1 minus the presence of its second-strongest pass conflict.
double vehicle_authority(const AvoidanceConfig& config, const NeighbourMessage& self,
                         std::span<const NeighbourMessage> neighbours);
// Step 2: layer 1's speed factor of `self` (1: not slowed for a pass). Reads the authorities.
double vehicle_speed_scale(const AvoidanceConfig& config, const NeighbourMessage& self,
                           std::span<const NeighbourMessage> neighbours);
// Step 3: the set-point `self` sends to its position loop: its reference, shifted and slowed by layer 1,
// or, where the barrier acts, position = its position and velocity = the nearest safe velocity. A passive
// vehicle's reference comes back unchanged.
// `space`: the walls the vehicle keeps its clearance from (nullptr: none); with walls a vehicle that hears
// no neighbour is filtered too.
Setpoint filter_vehicle(const AvoidanceConfig& config, const NeighbourMessage& self,
                        std::span<const NeighbourMessage> neighbours, const FreeSpace* space = nullptr);

// Step 3 for vehicle i of a Neighbourhood, given its selected neighbours and its active pass conflicts:
// writes `setpoint` (which holds i's reference) where it changes, and i's reference shift to `offset`.
// Both entry points run it.
enum class Change { none, shifted, constrained };
Change filter_setpoint(const AvoidanceConfig& c, std::size_t i, std::span<const std::size_t> list,
                       std::span<const PassConflict> conflicts, const Neighbourhood& fleet, Setpoint& setpoint,
                       Vec3& offset);

}  // namespace ef::avoidance
