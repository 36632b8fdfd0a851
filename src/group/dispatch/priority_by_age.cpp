// Priority by age (priority_by_age.hpp).
#include "group/dispatch/priority_by_age.hpp"

#include <algorithm>

namespace ef::dispatch {

bool older(const EventClaims& a, const EventClaims& b) {
  return a.time < b.time || (a.time == b.time && a.id < b.id);
}

std::vector<int> crowding(const EventClaims& e, const std::vector<EventClaims>& others, double spacing) {
  double extent = 0.0;
  for (const Vec3& s : e.slots) extent = std::max(extent, (s - e.position).head<2>().norm());
  const double reach = extent + 3.5 * spacing;
  std::vector<int> out;
  for (const auto& n : others) {
    if (n.id == e.id) continue;
    if (std::any_of(n.slots.begin(), n.slots.end(), [&](const Vec3& s) { return (s - e.position).head<2>().norm() < reach; }))
      out.push_back(n.id);
  }
  return out;
}

GiveWay give_way(const EventClaims& stalled, const std::vector<EventClaims>& others, double spacing) {
  GiveWay out;
  const auto near = crowding(stalled, others, spacing);
  const EventClaims* oldest = nullptr;
  for (const int id : near) {
    const auto it = std::find_if(others.begin(), others.end(), [&](const EventClaims& c) { return c.id == id; });
    if (older(*it, stalled) && (oldest == nullptr || older(*it, *oldest))) oldest = &*it;
  }
  if (oldest != nullptr)
    out.self_to = oldest->id;
  else
    out.others = near;
  return out;
}

}  // namespace ef::dispatch
