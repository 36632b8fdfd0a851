// Collision avoidance across a fleet in one call (the paper's III-C-3, "a circle of a radius that sets a
// safety margin around each UAV"): the batched form of vehicle_filter.hpp, the fast path the simulation
// uses, with the same result for every vehicle. In two layers (docs/avoidance.md):
//  1. Reciprocal passing (passing.hpp): the minimum-deviation pass of Fig. 11, with the crowd handover.
//  2. A control-barrier-function safety filter (barrier.hpp) on the velocity each vehicle's position loop
//     is about to command: the guarantee that keeps the *flown* trajectories apart whatever layer 1 did.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "core/free_space.hpp"
#include "core/messages.hpp"
#include "individual/avoidance/avoidance_config.hpp"
#include "individual/avoidance/neighbour_grid.hpp"
#include "individual/avoidance/passing.hpp"

namespace ef::avoidance {

class SafetyFilter {
 public:
  // `space`: the walls every vehicle keeps its clearance from (a FreeSpace without walls: none). With
  // walls the barrier holds a lone vehicle too.
  // `threads`: how many threads filter the set-points (the last step, each vehicle's own; core/parallel.hpp);
  // any number gives the same set-points, bit for bit.
  explicit SafetyFilter(AvoidanceConfig config, std::shared_ptr<const FreeSpace> space = nullptr, int threads = 1);

  // Replaces, in place, every set-point that needs it: a vehicle in a passing manoeuvre gets its shifted
  // reference (position + offset, slowed velocity); a command that would still bring its vehicle too
  // close to a neighbour becomes position = the vehicle's position, velocity = the nearest safe velocity
  // (a small QP per vehicle). states[i] and setpoints[i] are the same vehicle. Set-points are read as
  // references: position the point of the path to track, velocity its motion. Memoryless: the fleet may
  // change between calls.
  //
  // passive (empty, or one per vehicle): a non-zero entry marks a vehicle that ignores its set-point
  // (landing, say). Its set-point is left alone, and a vehicle near it answers alone for their distance
  // against its measured motion (dh/dt >= -gamma h in full, not half of it), since it will not do its share.
  //
  // ids (empty: the index is the id; else one per vehicle, distinct): every tie-break is on them, so that
  // vehicle i's set-point is filter_vehicle()'s for the messages of the others, bit for bit.
  //
  // commands (empty, or one per vehicle): the velocity each vehicle's position loop commands now, from its
  // last filtered set-point (commanded_velocity() of it); empty: the measured velocities stand in.
  void filter(std::span<const VehicleState> states, std::span<Setpoint> setpoints,
              std::span<const std::uint8_t> passive = {}, std::span<const int> ids = {},
              std::span<const Vec3> commands = {});

  // How many set-points the last call changed.
  std::size_t modified() const { return modified_; }
  // How many of them the barrier (layer 2) changed.
  std::size_t constrained() const { return constrained_; }
  const AvoidanceConfig& config() const { return config_; }
  const FreeSpace* space() const { return space_.get(); }
  // The distance the barrier keeps: separation + margin.
  double safety_distance() const { return config_.safety_distance(); }
  // The reference shift of vehicle i in the last call (zero outside a passing manoeuvre).
  const Vec3& pass_offset(std::size_t i) const { return offset_[i]; }
  // Layer 1's speed factor of vehicle i in the last call (1: not slowed for a pass).
  double pass_speed_scale(std::size_t i) const { return speed_scale_[i]; }
  // Layer 1's authority of vehicle i in the last call (crowd handover; 1: it holds its passes).
  double pass_authority(std::size_t i) const { return authority_[i]; }

 private:
  AvoidanceConfig config_;
  std::shared_ptr<const FreeSpace> space_;
  NeighbourGrid grid_;
  std::vector<Vec3> positions_;
  std::vector<Vec3> nominal_;
  std::vector<Setpoint> references_;
  std::vector<int> ids_;
  std::vector<double> speed_scale_;
  std::vector<double> authority_;  // layer 1's share of each vehicle's passes (crowd handover)
  std::vector<Vec3> offset_;
  std::vector<std::size_t> neighbours_;      // all lists, flat
  std::vector<std::size_t> neighbour_begin_;  // list of i: [begin[i], end[i])
  std::vector<std::size_t> neighbour_end_;
  std::vector<std::pair<double, std::size_t>> candidates_;  // one query's (squared distance, index)
  // Layer 1's active conflicts, those of vehicle i in [pass_begin_[i], pass_begin_[i + 1]).
  std::vector<PassConflict> pass_;
  std::vector<std::size_t> pass_begin_;
  std::size_t modified_ = 0;
  std::size_t constrained_ = 0;
  int threads_ = 1;
  std::vector<std::pair<std::size_t, std::size_t>> part_counts_;  // per part of step 3: (modified, constrained)
};

}  // namespace ef::avoidance
