// The neighbours a vehicle answers for (see neighbour_selection.hpp).
#include "individual/avoidance/neighbour_selection.hpp"

#include <algorithm>

#include "individual/avoidance/velocity_projection.hpp"

namespace ef::avoidance {

double neighbour_reach(const AvoidanceConfig& c, double fastest, double fastest_passive, double farthest_reference) {
  double reach = std::max(c.safety_distance() + (2.0 * fastest + fastest_passive) / c.barrier_gain, c.right_hand_range);
  // References within the passing ranges, whatever the vehicles' distance from their references.
  if (c.passing()) reach = std::max(reach, c.pass_range + c.pass_brake_range + 2.0 * farthest_reference);
  return reach;
}

std::size_t keep_nearest(std::pair<double, std::size_t>* candidates, std::size_t found, double reach,
                         std::span<const int> ids) {
  // A crowd keeps its closest kMaxNeighbours (by distance, ties by id: a unique set). The squared radius
  // that holds at least kMaxNeighbours is narrowed by counting (halving, then bisection; branch-free
  // passes that pipeline, unlike a selection's unpredictable branches), the candidates beyond it are
  // dropped, and the few left over (equal up to the bisection's resolution) go one at a time, the
  // farthest first.
  constexpr std::size_t kKeep = kMaxNeighbours;
  if (found <= kKeep) return found;
  const auto count_within = [&](double limit2) {
    std::size_t inside = 0;
    for (std::size_t e = 0; e < found; ++e) inside += static_cast<std::size_t>(candidates[e].first <= limit2);
    return inside;
  };
  double hi = reach * reach, lo = 0.0;  // count_within(hi) >= kKeep
  for (double limit2 = 0.5 * hi; limit2 > 1e-12; limit2 *= 0.5) {
    if (count_within(limit2) < kKeep) {
      lo = limit2;
      break;
    }
    hi = limit2;
  }
  for (int round = 0; round < 6; ++round) {
    const double mid = 0.5 * (lo + hi);
    (count_within(mid) >= kKeep ? hi : lo) = mid;
  }
  std::size_t kept = 0;
  for (std::size_t e = 0; e < found; ++e) {
    candidates[kept] = candidates[e];
    kept += static_cast<std::size_t>(candidates[e].first <= hi);
  }
  found = kept;
  for (; found > kKeep; --found) {
    std::size_t farthest = 0;
    for (std::size_t e = 1; e < found; ++e) {
      const auto& a = candidates[farthest];
      const auto& b = candidates[e];
      if (a.first < b.first || (a.first == b.first && ids[a.second] < ids[b.second])) farthest = e;
    }
    candidates[farthest] = candidates[found - 1];
  }
  return found;
}

}  // namespace ef::avoidance
