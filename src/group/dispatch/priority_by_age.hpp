// Priority by age, a rung of the stall resolution (docs/liveness.md, "Priority by age"): where unserved
// events crowd each other and one of them stalls, the younger give way to the older (first come, first
// served: by time, then id). A pure rule over the events' claims; the Group System carries it out
// (EventHandling::withdraw).
#pragma once

#include <vector>

#include "core/vec.hpp"

namespace ef::dispatch {

// What the rule reads of an event: when it came, where it is, and the slots it claims now.
struct EventClaims {
  int id = -1;
  double time = 0.0;
  Vec3 position = Vec3::Zero();
  std::vector<Vec3> slots;
};

// Whether a came before b: by time, then id.
bool older(const EventClaims& a, const EventClaims& b);

// The ids of `others` with a slot within reach of e: 3.5 slot spacings beyond e's farthest slot from its
// centre (as far as e's entry map looks, entry_order.hpp), in the plane; in the order of `others`.
std::vector<int> crowding(const EventClaims& e, const std::vector<EventClaims>& others, double spacing);

struct GiveWay {
  int self_to = -1;         // the stalled event gives way to this one (the oldest older event crowding it), or -1
  std::vector<int> others;  // else these give way to the stalled event (every younger one crowding it)
};

// At a stall report of `stalled`; `others`: the dispatched, unserved events besides it.
GiveWay give_way(const EventClaims& stalled, const std::vector<EventClaims>& others, double spacing);

}  // namespace ef::dispatch
