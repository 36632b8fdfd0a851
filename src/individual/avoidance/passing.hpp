// Layer 1, reciprocal passing (docs/avoidance.md): pairs whose references would come closer than
// pass_distance at their closest point of approach each shift their reference sideways by half the
// shortfall (the right-hand side of the relative motion when head-on), only while the references are
// within pass_range of each other, and slow to pass_speed for the manoeuvre: the minimum-deviation pass of
// Fig. 11. With the crowd handover, in three steps per vehicle, each needing its neighbours' result of the
// step before: pass_authority, pass_speed_scale, pass_shift.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "individual/avoidance/avoidance_config.hpp"
#include "individual/avoidance/neighbourhood.hpp"

namespace ef::avoidance {

// Layer 1 for one ordered pair (i, j) of references.
struct PassConflict {
  std::size_t neighbour = 0;      // j's index in the Neighbourhood
  bool active = false;
  double distance = 0.0;          // |q_j - q_i|
  Vec3 away = Vec3::Zero();       // unit: from q_j towards q_i
  Vec3 direction = Vec3::Zero();  // unit: i's shift
  double shift = 0.0;             // i's full shift (m)
};

// Appends to `out` vehicle i's active conflicts with the vehicles of `list` (its selected neighbours), in
// list order. Reads the references only.
void pass_conflicts(const AvoidanceConfig& c, std::size_t i, std::span<const std::size_t> list,
                    const Neighbourhood& fleet, std::vector<PassConflict>& out);

// Crowd handover: 1 - the presence of i's second-strongest conflict (1 within pass_range, falling to 0
// at pass_range + pass_brake_range). 1: layer 1 holds the pass; 0: it yields to the barrier.
double pass_authority(const AvoidanceConfig& c, std::span<const PassConflict> conflicts);

// Layer 1a: the factor on i's reference speed (1: not slowed). Reads fleet.authority of i and of its
// conflicts' neighbours.
double pass_speed_scale(const AvoidanceConfig& c, std::size_t i, std::span<const PassConflict> conflicts,
                        const Neighbourhood& fleet);

// Layer 1b: i's reference shift and its first and second time derivatives (feed-forward), capped at
// max_pass_offset. reference_velocity: i's reference velocity, slowed by its speed scale. Reads
// fleet.authority and fleet.speed_scale of i's conflicts' neighbours.
struct PassShift {
  Vec3 offset = Vec3::Zero(), rate = Vec3::Zero(), acceleration = Vec3::Zero();
};
PassShift pass_shift(const AvoidanceConfig& c, std::size_t i, const Vec3& reference_velocity,
                     std::span<const PassConflict> conflicts, const Neighbourhood& fleet);

}  // namespace ef::avoidance
