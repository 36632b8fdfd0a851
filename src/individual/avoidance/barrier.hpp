// Layer 2, the barrier (docs/avoidance.md): a control-barrier-function filter on the velocity a vehicle's
// position loop is about to command, the guarantee that keeps the *flown* trajectories apart whatever
// layer 1 did. With its deadlock breakers: the right-hand turn and the vertical way out.
#pragma once

#include <cstddef>
#include <span>

#include "individual/avoidance/avoidance_config.hpp"
#include "individual/avoidance/neighbourhood.hpp"

namespace ef::avoidance {

// The velocity nearest `wanted` (turned to the right where a neighbour blocks the way, and with a climb or
// descent where the barrier holds the vehicle still) for which dh/dt >= -gamma h holds against every
// vehicle of `list` (i's selected neighbours): i answers for half of it against a vehicle that does its
// share, for all of it against a passive one. Reads fleet.authority[i] (the crowd turn's angle).
Vec3 barrier_velocity(const AvoidanceConfig& c, std::size_t i, std::span<const std::size_t> list,
                      const Neighbourhood& fleet, const Vec3& wanted);

}  // namespace ef::avoidance
