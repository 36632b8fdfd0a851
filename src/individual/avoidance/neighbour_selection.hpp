// Which neighbours a vehicle answers for: those within a reach beyond which no layer can act, and of
// those the kMaxConstraints nearest (ties by id). Shared by the batched and the per-vehicle filter.
#pragma once

#include <cstddef>
#include <span>
#include <utility>

#include "individual/avoidance/avoidance_config.hpp"

namespace ef::avoidance {

// The distance beyond which a neighbour cannot make the barrier bind (gamma h / 2 exceeds any closing
// speed) nor its reference come within the passing ranges: from the fastest commanded speed, the fastest
// passive vehicle and the farthest a vehicle is from its reference, over the vehicles the caller sees.
double neighbour_reach(const AvoidanceConfig& c, double fastest, double fastest_passive, double farthest_reference);

// candidates[0, found): (squared distance, index) within `reach`, in query order. Keeps the
// kMaxConstraints nearest by (distance, id), ids[index] the id, in candidates[0, returned). Their order
// does not matter to the result's value (the projection is exact, layer 1 sums), so they are selected,
// not sorted; it is deterministic given the query order.
std::size_t keep_nearest(std::pair<double, std::size_t>* candidates, std::size_t found, double reach,
                         std::span<const int> ids);

}  // namespace ef::avoidance
