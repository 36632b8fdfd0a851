// Priority by age (priority_by_age.hpp).
#include "group/dispatch/priority_by_age.hpp"

#include <algorithm>

#include "core/messages.hpp"

namespace ef::dispatch {

bool older(const EventClaims& a, const EventClaims& b) { return came_before(a.time, a.id, b.time, b.id); }

namespace {

// How far from e's centre another event's slot crowds it: 3.5 spacings beyond e's farthest slot.
double reach_of(const EventClaims& e, double spacing) {
  double extent = 0.0;
  for (const Vec3& s : e.slots) extent = std::max(extent, (s - e.position).head<2>().norm());
  return extent + 3.5 * spacing;
}

bool crowds(const EventClaims& n, const EventClaims& e, double reach) {
  return n.id != e.id &&
         std::any_of(n.slots.begin(), n.slots.end(), [&](const Vec3& s) { return (s - e.position).head<2>().norm() < reach; });
}

}  // namespace

std::vector<int> crowding(const EventClaims& e, const std::vector<EventClaims>& others, double spacing) {
  const double reach = reach_of(e, spacing);
  std::vector<int> out;
  for (const auto& n : others)
    if (crowds(n, e, reach)) out.push_back(n.id);
  return out;
}

GiveWay give_way(const EventClaims& stalled, const std::vector<EventClaims>& others, double spacing) {
  const double reach = reach_of(stalled, spacing);
  GiveWay out;
  const EventClaims* oldest = nullptr;
  for (const auto& n : others) {
    if (!crowds(n, stalled, reach)) continue;
    out.others.push_back(n.id);
    if (older(n, stalled) && (oldest == nullptr || older(n, *oldest))) oldest = &n;
  }
  if (oldest != nullptr) {
    out.self_to = oldest->id;
    out.others.clear();
  }
  return out;
}

}  // namespace ef::dispatch
