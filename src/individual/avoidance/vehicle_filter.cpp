// One vehicle's avoidance from its neighbours' messages (see vehicle_filter.hpp).
#include "individual/avoidance/vehicle_filter.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <tuple>
#include <utility>
#include <vector>

#include "individual/avoidance/barrier.hpp"
#include "individual/avoidance/neighbour_grid.hpp"
#include "individual/avoidance/neighbour_selection.hpp"

namespace ef::avoidance {

namespace {
constexpr double kChanged = 1e-12;

// The vehicle (index 0) and its neighbours as a Neighbourhood, with the vehicle's selected neighbours.
struct Local {
  std::vector<VehicleState> states;
  std::vector<Vec3> positions;
  std::vector<Setpoint> references;
  std::vector<Vec3> nominal;
  std::vector<Vec3> commands;
  std::vector<std::uint8_t> passive;
  std::vector<int> ids;
  std::vector<double> authority;
  std::vector<double> speed_scale;
  std::vector<std::size_t> list;  // indices into the above
  std::vector<PassConflict> conflicts;

  const FreeSpace* space = nullptr;

  Neighbourhood view() const {
    return {states, positions, references, nominal, commands, passive, ids, authority, speed_scale, space};
  }
};

Local gather(const AvoidanceConfig& c, const NeighbourMessage& self, std::span<const NeighbourMessage> neighbours) {
  Local local;
  const std::size_t n = neighbours.size() + 1;
  for (std::size_t k = 0; k < n; ++k) {
    const NeighbourMessage& m = k == 0 ? self : neighbours[k - 1];
    assert(m.state.position.allFinite() && m.reference.position.allFinite() && m.reference.velocity.allFinite());
    local.states.push_back(m.state);
    local.positions.push_back(m.state.position);
    local.references.push_back(m.reference);
    local.nominal.push_back(commanded_velocity(c, m.state, m.reference));
    local.commands.push_back(m.command.value_or(m.state.velocity));
    local.passive.push_back(m.passive ? 1 : 0);
    local.ids.push_back(m.id);
    local.authority.push_back(m.authority);
    local.speed_scale.push_back(m.speed_scale);
  }
  // The reach as the batched filter takes it, over the vehicles heard.
  double fastest = 0.0, farthest_reference = 0.0, fastest_passive = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    fastest = std::max(fastest, local.nominal[k].norm());
    farthest_reference = std::max(farthest_reference, (local.references[k].position - local.positions[k]).norm());
  }
  for (std::size_t k = 0; k < n; ++k)
    if (local.passive[k] != 0) fastest_passive = std::max(fastest_passive, local.states[k].velocity.norm());
  const double reach = neighbour_reach(c, fastest, fastest_passive, farthest_reference);
  // The candidates in the order a grid of cell edge `reach` meets them, by (cell key, id): then the
  // selection, and every sum and projection after it, run in the batched filter's order.
  const double reach2 = reach * reach;
  const auto home = NeighbourGrid::cell_of(local.positions[0], reach);
  std::vector<std::tuple<NeighbourGrid::Key, int, std::size_t>> met;
  for (std::size_t k = 1; k < n; ++k) {
    assert(local.ids[k] != local.ids[0]);
    const auto key = NeighbourGrid::key_of(NeighbourGrid::cell_of(local.positions[k], reach));
    if (NeighbourGrid::visits(home, key) && (local.positions[k] - local.positions[0]).squaredNorm() <= reach2)
      met.emplace_back(key, local.ids[k], k);
  }
  std::sort(met.begin(), met.end());
  std::vector<std::pair<double, std::size_t>> candidates;
  for (const auto& [key, id, k] : met)
    candidates.emplace_back((local.positions[k] - local.positions[0]).squaredNorm(), k);
  const std::size_t kept = keep_nearest(candidates.data(), candidates.size(), reach, local.ids);
  for (std::size_t e = 0; e < kept; ++e) local.list.push_back(candidates[e].second);
  if (c.passing()) pass_conflicts(c, 0, local.list, local.view(), local.conflicts);
  return local;
}
}  // namespace

double vehicle_authority(const AvoidanceConfig& config, const NeighbourMessage& self,
                         std::span<const NeighbourMessage> neighbours) {
  assert_valid(config);
  if (neighbours.empty() || !config.passing()) return 1.0;
  return pass_authority(config, gather(config, self, neighbours).conflicts);
}

double vehicle_speed_scale(const AvoidanceConfig& config, const NeighbourMessage& self,
                           std::span<const NeighbourMessage> neighbours) {
  assert_valid(config);
  if (neighbours.empty() || !config.passing()) return 1.0;
  const Local local = gather(config, self, neighbours);
  return pass_speed_scale(config, 0, local.conflicts, local.view());
}

Setpoint filter_vehicle(const AvoidanceConfig& config, const NeighbourMessage& self,
                        std::span<const NeighbourMessage> neighbours, const FreeSpace* space) {
  assert_valid(config);
  Setpoint out = self.reference;
  const bool walled = space != nullptr && space->bounded();
  if ((neighbours.empty() && !walled) || self.passive) return out;
  Local local = gather(config, self, neighbours);
  local.space = walled ? space : nullptr;
  Vec3 offset;
  filter_setpoint(config, 0, local.list, local.conflicts, local.view(), out, offset);
  return out;
}

Change filter_setpoint(const AvoidanceConfig& c, std::size_t i, std::span<const std::size_t> list,
                       std::span<const PassConflict> conflicts, const Neighbourhood& fleet, Setpoint& setpoint,
                       Vec3& offset) {
  const Setpoint& original = fleet.references[i];
  const VehicleState& state = fleet.states[i];
  const double scale = fleet.speed_scale[i];
  const Vec3 reference_velocity = original.velocity * scale;
  const Vec3 acceleration = original.acceleration * (scale * scale);  // centripetal: v^2 / r
  PassShift shift;
  if (c.passing()) shift = pass_shift(c, i, reference_velocity, conflicts, fleet);
  offset = shift.offset;
  const Vec3 desired_reference = original.position + shift.offset;
  const Vec3 desired_feed = reference_velocity + shift.rate;
  const Vec3 desired_acceleration = acceleration + shift.acceleration;
  const Vec3 wanted = desired_feed + c.position_gain * (desired_reference - state.position) +
                      c.acceleration_gain * desired_acceleration;
  Vec3 safe = barrier_velocity(c, i, list, fleet, wanted);
  if ((safe - wanted).norm() > kChanged) {
    // A barrier-modified command: position = the vehicle's, velocity = the safe one. Scaling towards zero
    // keeps every constraint with bound <= 0 satisfied.
    if (safe.norm() > c.max_speed) safe *= c.max_speed / safe.norm();
    assert(safe.allFinite());
    setpoint.position = state.position;
    setpoint.velocity = safe;
    setpoint.acceleration = Vec3::Zero();
    setpoint.velocity_command = true;
    return Change::constrained;
  }
  if (scale < 1.0 || shift.offset.squaredNorm() > 0.0) {
    assert(desired_reference.allFinite() && desired_feed.allFinite() && shift.acceleration.allFinite());
    setpoint.position = desired_reference;
    setpoint.velocity = desired_feed;
    setpoint.acceleration = desired_acceleration;
    return Change::shifted;
  }
  return Change::none;
}

}  // namespace ef::avoidance
