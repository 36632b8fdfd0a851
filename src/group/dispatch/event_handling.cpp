// Event Handling: first come, first served dispatch; see event_handling.hpp.
#include "group/dispatch/event_handling.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "group/dispatch/assignment.hpp"
#include "group/dispatch/slot_manager.hpp"
#include "group/dispatch/slots.hpp"

namespace ef::dispatch {

const char* to_string(QueuePolicy policy) { return policy == QueuePolicy::hold ? "hold" : "wait"; }

EventHandling::EventHandling(const Grid& grid, DispatchConfig config, std::optional<FreeSpace> space)
    : grid_(grid),
      space_(space ? std::move(*space) : FreeSpace(grid, {}, 0.0)),
      open_(grid, space_.obstacles(), 0.0),
      config_(config),
      field_(grid),
      graph_(std::make_shared<const GridGraph>(grid)),
      components_(*graph_),
      scratch_(grid.size(), 0) {}

void EventHandling::grow_until(planning::FieldSearch& search, const std::vector<std::size_t>& cells, std::size_t want) {
  std::size_t have = 0;
  for (std::size_t c : cells) have += search.settled(c) ? 1 : 0;
  while (have < want) {
    const std::size_t c = search.settle_next();
    if (c >= scratch_.size()) break;  // complete
    have += scratch_[c];
  }
}

std::vector<Vec3> EventHandling::place(const Vec3& centre, int uavs, const std::vector<Vec3>& claimed,
                                       double spacing) const {
  auto on_ring = [&](double ring) {
    auto slots = place_slots(space_, centre, uavs, ring, claimed, spacing);
    if (slots.empty() && space_.clearance() > 0.0 && place_slots(space_, centre, uavs, ring, {}, spacing).empty())
      slots = place_slots(open_, centre, uavs, ring, claimed, spacing);
    return slots;
  };
  if (config_.ring_spacing > config_.separation) {
    auto wide = on_ring(config_.ring_spacing);
    if (!wide.empty()) return wide;
  }
  return on_ring(config_.separation);
}

std::optional<std::string> EventHandling::check(const Event& event, int active_vehicles) const {
  for (int d = 0; d < 3; ++d)
    if (!std::isfinite(event.position[d])) return std::string("its position is not a finite number");
  if (!grid_.contains(event.position)) return std::string("outside the domain");
  if (!free_point(grid_, event.position)) return std::string("in a blocked cell");
  if (event.uavs < 1) return fmt::format("it needs {} UAVs; at least 1 is required", event.uavs);
  if (event.uavs > active_vehicles)
    return fmt::format("it needs {} UAVs but only {} are in service", event.uavs, active_vehicles);
  if (place(event.position, event.uavs, {}, config_.separation).empty())
    return fmt::format("no free room for {} slots {} m apart around it", event.uavs, config_.separation);
  return std::nullopt;
}

std::optional<std::string> EventHandling::submit(const Event& event, int active_vehicles) {
  if (auto reason = check(event, active_vehicles)) return reason;
  Entry entry;
  entry.event = event;
  // The slots are placed when the event's turn comes, against the slots claimed then.
  entry.holder.assign(static_cast<std::size_t>(event.uavs), -1);
  insert(std::move(entry));
  return std::nullopt;
}

void EventHandling::insert(Entry entry) {
  auto later = [&](const Entry& e) { return came_before(entry.event, e.event); };
  auto at = std::find_if(queue_.begin(), queue_.end(), later);
  queue_.insert(at, std::move(entry));
}

void EventHandling::reopen(int event, int vehicle) {
  for (auto& e : queue_)
    if (e.event.id == event)
      for (int& h : e.holder)
        if (h == vehicle) h = -1;
  for (auto it = assigned_.begin(); it != assigned_.end(); ++it) {
    if (it->event.id != event) continue;
    Entry entry = std::move(*it);
    assigned_.erase(it);
    for (int& h : entry.holder)
      if (h == vehicle) h = -1;
    insert(std::move(entry));
    return;
  }
}

std::vector<std::pair<int, Vec3>> EventHandling::respace(int event, double extra, const FleetStatus& fleet) {
  Entry* entry = find(event);
  if (entry == nullptr || entry->slots.empty()) return {};
  std::vector<Vec3> others = claimed_slots(fleet);
  for (const Vec3& s : entry->slots)
    if (auto it = std::find(others.begin(), others.end(), s); it != others.end()) others.erase(it);
  const double spacing = config_.spacing() + extra;
  const double ring = std::max(config_.separation, config_.ring_spacing);
  auto slots = place_slots(space_, entry->event.position, entry->event.uavs, ring, others, spacing);
  if (slots.empty() && ring > config_.separation)
    slots = place_slots(space_, entry->event.position, entry->event.uavs, config_.separation, others, spacing);
  if (slots.empty()) return {};
  entry->slots = std::move(slots);
  entry->field.clear();
  std::vector<std::pair<int, Vec3>> moved;
  for (std::size_t s = 0; s < entry->slots.size(); ++s)
    if (entry->holder[s] >= 0) moved.emplace_back(entry->holder[s], entry->slots[s]);
  return moved;
}

void EventHandling::withdraw(int event, int until) {
  auto take = [&](std::vector<Entry>& from) -> std::optional<Entry> {
    auto it = std::find_if(from.begin(), from.end(), [&](const Entry& e) { return e.event.id == event; });
    if (it == from.end()) return std::nullopt;
    Entry entry = std::move(*it);
    from.erase(it);
    return entry;
  };
  auto entry = take(queue_);
  if (!entry) entry = take(assigned_);
  if (!entry) return;
  entry->slots.clear();
  entry->field.clear();
  std::fill(entry->holder.begin(), entry->holder.end(), -1);
  entry->after = until;
  insert(std::move(*entry));
}

void EventHandling::complete(int event) {
  auto match = [&](const Entry& e) { return e.event.id == event; };
  std::erase_if(assigned_, match);
  std::erase_if(queue_, match);
}

std::vector<Vec3> EventHandling::claimed_slots(const FleetStatus& fleet) const {
  std::vector<Vec3> claimed;
  for (const auto& e : assigned_) claimed.insert(claimed.end(), e.slots.begin(), e.slots.end());
  for (const auto& e : queue_)
    if (std::any_of(e.holder.begin(), e.holder.end(), [](int h) { return h >= 0; }))
      claimed.insert(claimed.end(), e.slots.begin(), e.slots.end());
  // UAVs out of service hold their position (landed where they failed).
  for (std::size_t v = 0; v < fleet.positions.size(); ++v)
    if (!fleet.active[v]) claimed.push_back(fleet.positions[v]);
  return claimed;
}

std::vector<int> EventHandling::queue() const {
  std::vector<int> out;
  for (const auto& e : queue_) out.push_back(e.event.id);
  return out;
}

const EventHandling::Entry* EventHandling::find(int event) const {
  for (const auto& e : queue_)
    if (e.event.id == event) return &e;
  for (const auto& e : assigned_)
    if (e.event.id == event) return &e;
  return nullptr;
}

std::vector<Vec3> EventHandling::slots(int event) const {
  const Entry* e = find(event);
  return e ? e->slots : std::vector<Vec3>{};
}

std::vector<int> EventHandling::holders(int event) const {
  const Entry* e = find(event);
  return e ? e->holder : std::vector<int>{};
}

DispatchOutcome EventHandling::dispatch(const FleetStatus& fleet) {
  DispatchOutcome out;
  const std::size_t n = fleet.positions.size();
  std::vector<bool> free = fleet.free;
  std::vector<std::size_t> cell_of(n, grid_.size());
  for (std::size_t v = 0; v < n; ++v)
    if (fleet.active[v]) cell_of[v] = field_.nearest_free_cell(fleet.positions[v]);
  int active = 0;
  for (std::size_t v = 0; v < n; ++v) active += fleet.active[v] ? 1 : 0;
  std::vector<Vec3> claimed = claimed_slots(fleet);

  std::size_t k = 0;
  while (k < queue_.size()) {
    Entry& entry = queue_[k];
    std::vector<std::size_t> candidates;
    for (std::size_t v = 0; v < n; ++v)
      if (free[v] && fleet.active[v]) candidates.push_back(v);
    if (entry.event.uavs > active) {
      out.rejected.emplace_back(entry.event.id, fmt::format("it needs {} UAVs but only {} remain in service",
                                                            entry.event.uavs, active));
      queue_.erase(queue_.begin() + static_cast<std::ptrdiff_t>(k));
      continue;
    }
    if (candidates.empty()) break;
    if (entry.after >= 0) {
      // Giving way to an older event (withdraw): it waits, as an event that cannot be placed yet.
      if (find(entry.after) != nullptr) {
        ++k;
        continue;
      }
      entry.after = -1;
    }
    const bool unclaimed = std::all_of(entry.holder.begin(), entry.holder.end(), [](int h) { return h < 0; });
    if (unclaimed) {
      // Placed against what is claimed now; an event that cannot be placed yet waits, keeping its
      // place, and does not hold up the events behind it.
      auto slots = place(entry.event.position, entry.event.uavs, claimed, config_.slot_spacing);
      if (slots.empty()) {
        // Claims of other events are released when they end; the positions of UAVs out of service stay.
        // An event that those alone leave no room for would wait for ever: it is rejected.
        std::vector<Vec3> held;
        for (std::size_t v = 0; v < n; ++v)
          if (!fleet.active[v]) held.push_back(fleet.positions[v]);
        if (!held.empty() && place(entry.event.position, entry.event.uavs, held, config_.slot_spacing).empty()) {
          out.rejected.emplace_back(entry.event.id, "no room for its slots beside the UAVs out of service");
          queue_.erase(queue_.begin() + static_cast<std::ptrdiff_t>(k));
          continue;
        }
        ++k;
        continue;
      }
      if (slots != entry.slots) {
        entry.slots = std::move(slots);
        entry.field.clear();
      }
    }
    if (!unclaimed) {
      // A partly held event (one of its UAVs failed, say): an open slot that a UAV out of service now
      // takes moves to the nearest place that keeps the spacing, within one separation of the event's
      // ring (the ring it was placed with: wider in a faulted scenario). Until there is one, the event
      // waits; where the UAVs out of service and the event's own other slots alone leave none, it would
      // wait for ever, and is rejected (as an unclaimed event is).
      const double spacing = config_.spacing();
      const double ring = std::max(config_.separation, config_.ring_spacing);
      auto replace = [&](std::size_t s, const std::vector<Vec3>& claims) {
        auto moved = replace_slot(space_, entry.event.position, entry.event.uavs, config_.separation, claims, spacing,
                                  entry.slots[s], ring);
        if (!moved)
          moved = replace_slot(open_, entry.event.position, entry.event.uavs, config_.separation, claims, spacing,
                               entry.slots[s], ring);
        return moved;
      };
      bool placed = true, never = false;
      for (std::size_t s = 0; s < entry.slots.size() && placed; ++s) {
        if (entry.holder[s] >= 0) continue;
        bool taken = false;
        for (std::size_t v = 0; v < n; ++v)
          taken = taken || (!fleet.active[v] && (fleet.positions[v] - entry.slots[s]).norm() < spacing - 1e-9);
        if (!taken) continue;
        std::vector<Vec3> others = claimed;
        if (auto it = std::find(others.begin(), others.end(), entry.slots[s]); it != others.end()) others.erase(it);
        const auto moved = replace(s, others);
        if (!moved) {
          placed = false;
          std::vector<Vec3> lasting;
          for (std::size_t v = 0; v < n; ++v)
            if (!fleet.active[v]) lasting.push_back(fleet.positions[v]);
          for (std::size_t o = 0; o < entry.slots.size(); ++o)
            if (o != s) lasting.push_back(entry.slots[o]);
          never = !replace(s, lasting);
          break;
        }
        std::replace(claimed.begin(), claimed.end(), entry.slots[s], *moved);
        entry.slots[s] = *moved;
        entry.field.clear();
      }
      if (never) {
        out.rejected.emplace_back(entry.event.id, "no room for its open slot beside the UAVs out of service");
        queue_.erase(queue_.begin() + static_cast<std::ptrdiff_t>(k));
        continue;
      }
      if (!placed) {
        ++k;
        continue;
      }
    }
    if (entry.field.empty()) {
      for (const Vec3& s : entry.slots) entry.field.emplace_back(graph_, field_.nearest_free_cell(s));
    }
    std::vector<std::size_t> open;
    for (std::size_t s = 0; s < entry.slots.size(); ++s)
      if (entry.holder[s] < 0) open.push_back(s);
    // Can enough UAVs in service reach this event at all? (A travel field from the slot is finite at
    // the UAV's cell exactly when the two cells are joined.)
    int reachable = 0;
    for (std::size_t v = 0; v < n; ++v)
      if (fleet.active[v] && components_.joined(entry.field[0].source(), cell_of[v])) ++reachable;
    if (reachable < entry.event.uavs) {
      out.rejected.emplace_back(entry.event.id, fmt::format("only {} UAVs in service can reach it, it needs {}",
                                                            reachable, entry.event.uavs));
      queue_.erase(queue_.begin() + static_cast<std::ptrdiff_t>(k));
      continue;
    }
    std::vector<std::size_t> usable;
    for (std::size_t v : candidates)
      if (components_.joined(entry.field[open[0]].source(), cell_of[v])) usable.push_back(v);
    if (usable.empty()) {
      ++k;
      continue;
    }
    // The fields are grown only as far as the assignment below can look (its result is that of whole
    // fields, bit for bit). With at least as many usable UAVs as open slots: each open slot's field is
    // grown until it has settled open.size() usable UAVs, and every field then to the farthest of those
    // distances, R. Each slot then has open.size() UAVs within R, so a matching within R exists (Hall's
    // condition) and the bottleneck B* is at most R; the bottleneck assignment's result depends only on
    // the costs up to B* (the costs above it are capped off before the minimum sum), and a UAV beyond R
    // counts as forbidden here, which changes no cost up to R. With fewer usable UAVs than open slots
    // (`hold`), every usable UAV's cost to every open slot is needed: the fields grow until all are settled.
    {
      std::vector<std::size_t> cells;
      for (std::size_t v : usable) cells.push_back(cell_of[v]);
      for (std::size_t c : cells) ++scratch_[c];
      if (usable.size() >= open.size()) {
        double radius = 0.0;
        std::vector<double> near;
        for (std::size_t s : open) {
          grow_until(entry.field[s], cells, open.size());
          near.clear();
          for (std::size_t c : cells)
            if (entry.field[s].settled(c)) near.push_back(entry.field[s].distance(c));
          if (near.size() < open.size()) {
            radius = planning::unreachable;
            break;
          }
          std::nth_element(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(open.size() - 1), near.end());
          radius = std::max(radius, near[open.size() - 1]);
        }
        for (std::size_t s : open) entry.field[s].grow_to(radius);
      } else if (config_.queue == QueuePolicy::hold) {
        for (std::size_t s : open) grow_until(entry.field[s], cells, cells.size());
      }
      for (std::size_t c : cells) --scratch_[c];
    }
    auto travel = [&](std::size_t v, std::size_t s) { return entry.field[s].distance(cell_of[v]) / config_.speed; };
    std::vector<std::pair<std::size_t, std::size_t>> chosen;  // (vehicle, slot)
    if (usable.size() >= open.size()) {
      // All open slots filled now: candidates x slots, the m-th arrival as early as possible.
      std::vector<std::vector<double>> cost(usable.size(), std::vector<double>(open.size()));
      for (std::size_t r = 0; r < usable.size(); ++r)
        for (std::size_t c = 0; c < open.size(); ++c) cost[r][c] = travel(usable[r], open[c]);
      const auto result = bottleneck_assignment(cost);
      if (result.feasible)
        for (std::size_t c = 0; c < open.size(); ++c)
          chosen.emplace_back(usable[static_cast<std::size_t>(result.row_of[c])], open[c]);
    } else if (config_.queue == QueuePolicy::hold) {
      // Too few: every usable UAV takes a distinct open slot, the latest of them as early as possible.
      std::vector<std::vector<double>> cost(open.size(), std::vector<double>(usable.size()));
      for (std::size_t r = 0; r < open.size(); ++r)
        for (std::size_t c = 0; c < usable.size(); ++c) cost[r][c] = travel(usable[c], open[r]);
      const auto result = bottleneck_assignment(cost);
      if (result.feasible)
        for (std::size_t c = 0; c < usable.size(); ++c)
          chosen.emplace_back(usable[c], open[static_cast<std::size_t>(result.row_of[c])]);
    } else {
      break;  // wait: strict first come, first served; later events wait behind this one
    }
    if (chosen.empty()) {
      ++k;
      continue;
    }
    std::sort(chosen.begin(), chosen.end());
    Assignment a;
    a.event = entry.event.id;
    for (const auto& [v, s] : chosen) {
      entry.holder[s] = static_cast<int>(v);
      free[v] = false;
      a.vehicles.push_back(static_cast<int>(v));
      a.slots.push_back(entry.slots[s]);
    }
    out.assignments.push_back(std::move(a));
    if (unclaimed) claimed.insert(claimed.end(), entry.slots.begin(), entry.slots.end());
    if (std::all_of(entry.holder.begin(), entry.holder.end(), [](int h) { return h >= 0; })) {
      entry.field.clear();
      entry.field.shrink_to_fit();
      assigned_.push_back(std::move(entry));
      queue_.erase(queue_.begin() + static_cast<std::ptrdiff_t>(k));
    } else {
      ++k;
    }
  }
  return out;
}

}  // namespace ef::dispatch
