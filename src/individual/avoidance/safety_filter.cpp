// The safety filter across a fleet in one call (see safety_filter.hpp): the neighbour lists from one grid,
// then the per-vehicle steps of vehicle_filter.hpp, each over the whole fleet before the next.
#include "individual/avoidance/safety_filter.hpp"

#include <algorithm>
#include <cassert>
#include <numeric>
#include <utility>

#include "core/parallel.hpp"
#include "individual/avoidance/neighbour_selection.hpp"
#include "individual/avoidance/neighbourhood.hpp"
#include "individual/avoidance/vehicle_filter.hpp"

namespace ef::avoidance {

namespace {
// The fewest vehicles a part of the last step is given: one vehicle's filter takes well under a
// microsecond, about what handing a part to another thread costs.
constexpr std::size_t kVehiclesPerPart = 16;
}  // namespace

SafetyFilter::SafetyFilter(AvoidanceConfig config, std::shared_ptr<const FreeSpace> space, int threads)
    : config_(config), space_(std::move(space)), threads_(resolve_threads(threads)) {
  assert_valid(config_);
}

void SafetyFilter::filter(std::span<const VehicleState> states, std::span<Setpoint> setpoints,
                          std::span<const std::uint8_t> passive, std::span<const int> ids,
                          std::span<const Vec3> commands) {
  assert(states.size() == setpoints.size());
  assert(passive.empty() || passive.size() == states.size());
  assert(ids.empty() || ids.size() == states.size());
  assert(commands.empty() || commands.size() == states.size());
  const auto is_passive = [&](std::size_t k) { return !passive.empty() && passive[k] != 0; };
  const std::size_t n = states.size();
  modified_ = 0;
  constrained_ = 0;
  offset_.assign(n, Vec3::Zero());
  speed_scale_.assign(n, 1.0);
  authority_.assign(n, 1.0);
  const bool walled = space_ && space_->bounded();
  if (n == 0 || (n < 2 && !walled)) return;
  const AvoidanceConfig& c = config_;
  const bool passing = c.passing();
  if (ids.empty()) {
    ids_.resize(n);
    std::iota(ids_.begin(), ids_.end(), 0);
  } else {
    ids_.assign(ids.begin(), ids.end());
  }
  positions_.resize(n);
  nominal_.resize(n);
  references_.assign(setpoints.begin(), setpoints.end());  // layer 1 reads them while they change
  double fastest = 0.0, farthest_reference = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    positions_[i] = states[i].position;
    assert(positions_[i].allFinite());
    assert(setpoints[i].position.allFinite() && setpoints[i].velocity.allFinite());
    const Vec3 v = commanded_velocity(c, states[i], setpoints[i]);
    nominal_[i] = v;
    fastest = std::max(fastest, v.norm());
    farthest_reference = std::max(farthest_reference, (setpoints[i].position - states[i].position).norm());
  }
  // A passive vehicle's own motion adds to the closing speed that its neighbours answer for.
  double fastest_passive = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    if (is_passive(i)) fastest_passive = std::max(fastest_passive, states[i].velocity.norm());
  const double reach = neighbour_reach(c, fastest, fastest_passive, farthest_reference);
  grid_.build(positions_, reach, ids);
  neighbours_.clear();
  if (candidates_.size() < n) candidates_.resize(n);  // room for every vehicle: the grid writes unchecked
  neighbour_begin_.resize(n);
  neighbour_end_.resize(n);
  // In cell order, so that the vehicles of one cell share the grid's column look-ups.
  for (const auto& entry : grid_.order()) {
    const std::size_t i = entry.second;
    neighbour_begin_[i] = neighbours_.size();
    const std::size_t found = grid_.neighbours_by_distance(i, reach, candidates_.data());
    const std::size_t kept = keep_nearest(candidates_.data(), found, reach, ids_);
    for (std::size_t e = 0; e < kept; ++e) neighbours_.push_back(candidates_[e].second);
    neighbour_end_[i] = neighbours_.size();
  }
  const auto list = [&](std::size_t i) {
    return std::span<const std::size_t>(neighbours_.data() + neighbour_begin_[i],
                                        neighbour_end_[i] - neighbour_begin_[i]);
  };
  const auto conflicts = [&](std::size_t i) {
    return std::span<const PassConflict>(pass_.data() + pass_begin_[i], pass_begin_[i + 1] - pass_begin_[i]);
  };
  const Neighbourhood fleet{states, positions_, references_, nominal_, commands, passive, ids_, authority_, speed_scale_,
                            walled ? space_.get() : nullptr};

  // Layer 1, steps 1 and 2 of vehicle_filter.hpp for every vehicle. Only the active conflicts are kept
  // (compactly, per vehicle): the later steps visit just those.
  pass_.clear();
  pass_begin_.assign(n + 1, 0);
  if (passing) {
    for (std::size_t i = 0; i < n; ++i) {
      pass_begin_[i] = pass_.size();
      pass_conflicts(c, i, list(i), fleet, pass_);
      authority_[i] = avoidance::pass_authority(c, std::span<const PassConflict>(pass_).subspan(pass_begin_[i]));
    }
    pass_begin_[n] = pass_.size();
    for (std::size_t i = 0; i < n; ++i) speed_scale_[i] = avoidance::pass_speed_scale(c, i, conflicts(i), fleet);
  }
  // Step 3: the shift and the barrier, each vehicle on its own (it reads the fleet's references, never
  // the set-points being written), in parts of consecutive vehicles; the counts are summed afterwards.
  const std::size_t parts = std::clamp<std::size_t>(n / kVehiclesPerPart, 1, static_cast<std::size_t>(threads_));
  part_counts_.assign(parts, {0, 0});
  run_parts(static_cast<int>(parts), [&](int part) {
    const auto p = static_cast<std::size_t>(part);
    auto& [modified, constrained] = part_counts_[p];
    for (std::size_t i = n * p / parts; i < n * (p + 1) / parts; ++i) {
      if (is_passive(i)) continue;  // it ignores its set-point: nothing to change
      const Change change = filter_setpoint(c, i, list(i), conflicts(i), fleet, setpoints[i], offset_[i]);
      modified += change != Change::none;
      constrained += change == Change::constrained;
    }
  });
  for (const auto& [modified, constrained] : part_counts_) {
    modified_ += modified;
    constrained_ += constrained;
  }
}

}  // namespace ef::avoidance
