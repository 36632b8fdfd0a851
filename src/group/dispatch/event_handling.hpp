// The Group System's Event Handling module (paper section II and Fig. 1): events are served first come,
// first served; each gets the m free UAVs that reach it soonest along their planned paths, placed on the
// event's slots so that the m-th arrival is as early as possible. An event that needs more UAVs than are
// free waits in the queue (ERRATA note 9). It talks to the rest only through value types: Event in,
// Assignment out, and the fleet's positions and availability as plain vectors.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/free_space.hpp"
#include "core/grid.hpp"
#include "core/messages.hpp"
#include "core/vec.hpp"
#include "individual/planning/field_search.hpp"
#include "individual/planning/grid_components.hpp"
#include "individual/planning/travel_field.hpp"

namespace ef::dispatch {

// The travel distances Event Handling ranks the fleet by are the planner's (individual/planning/).


// What an event at the head of the queue does while fewer UAVs are free than it still needs.
enum class QueuePolicy {
  hold,  // it takes the free UAVs now and holds them (they fly to their slots and wait there)
  wait   // it takes none until enough are free at once
};
const char* to_string(QueuePolicy policy);

struct DispatchConfig {
  double separation = 0.5;  // vehicle.separation: the slots' spacing
  double speed = 1.0;       // flight speed for travel times (vehicle.max_speed)
  QueuePolicy queue = QueuePolicy::wait;  // measured better than hold (docs/mission.md)
  // Kept between claimed slots of different events, from UAVs out of service, and between slots placed one
  // by one (place_slots' `spacing`; 0: separation). The Group System passes the avoidance's safety distance.
  double slot_spacing = 0.0;
  // The spacing of an event's ring (0: separation, cli.md's ring). A scenario with faults passes the
  // avoidance's widened safety distance: its UAVs cannot hold a ring only `separation` wide (docs/soak.md).
  // Where that ring cannot be placed, the normative one is tried, so that no event waits on it.
  double ring_spacing = 0.0;
  // What slots of different events, slots placed one by one and UAVs out of service keep between them.
  double spacing() const { return separation > slot_spacing ? separation : slot_spacing; }
};

// What the Group System knows of the fleet at one tick: position (domain coordinates), whether the UAV
// is free (neither on an event nor failed), and whether it is in service at all (not failed).
struct FleetStatus {
  std::vector<Vec3> positions;
  std::vector<bool> free;
  std::vector<bool> active;
};

struct DispatchOutcome {
  // New assignments: each lists only the vehicles sent in this call, with their slots.
  std::vector<Assignment> assignments;
  // Events taken off the queue because they can no longer be served, with the reason.
  std::vector<std::pair<int, std::string>> rejected;
};

class EventHandling {
 public:
  // Slots are placed in `space`'s clear part (FreeSpace::clear); without it, in the free cells.
  EventHandling(const Grid& grid, DispatchConfig config, std::optional<FreeSpace> space = std::nullopt);

  // Why the event must be rejected at once (outside the domain, in a blocked cell, uavs < 1, more UAVs
  // than are in service, no room for its slots), or nullopt when it can be queued.
  std::optional<std::string> check(const Event& event, int active_vehicles) const;
  // Checks the event and queues it (first come, first served by (time, id)). Returns the rejection
  // reason, or nullopt when queued.
  std::optional<std::string> submit(const Event& event, int active_vehicles);
  // A vehicle of event `event` dropped out before the event was served: its slot opens again and the
  // event takes its place in the queue by its original time.
  void reopen(int event, int vehicle);

  // A rung of the stall resolution (docs/liveness.md): the event's slots placed again, `extra` metres more
  // apart than slot_spacing (from each other when placed one by one, and from every other claim; still
  // within one separation of the event's ring, as cli.md rules), each held
  // slot keeping its vehicle. Returns (vehicle, new slot) for every held slot, or nothing when no such set
  // fits now (the slots then stay).
  std::vector<std::pair<int, Vec3>> respace(int event, double extra, const FleetStatus& fleet);

  // A rung of the stall resolution (docs/liveness.md, "Priority by age"): the event gives way to the
  // older event `until`: its slots and vehicles are released, and it waits in the queue at its place by
  // its time, taking no UAVs and holding up no event behind it, until `until` is over (complete(), or
  // rejected); then it is placed again as a new event is.
  void withdraw(int event, int until);

  // The event is over (served and its service done): its slots are no longer claimed.
  void complete(int event);

  // First come, first served: walks the queue in order and hands free UAVs to events. An event's slots
  // are placed when it first takes UAVs, clear of every slot claimed then (slot_manager.hpp).
  DispatchOutcome dispatch(const FleetStatus& fleet);

  // Travel time (s) along the planned grid path from p to every cell, for tests and the coverage bound.
  const std::vector<double>& travel_lengths_from(const Vec3& p) { return field_.compute(p); }

  std::size_t queued() const { return queue_.size(); }
  // Event ids in queue order.
  std::vector<int> queue() const;
  // The slots of a queued or dispatched event (empty if unknown).
  std::vector<Vec3> slots(int event) const;
  // The vehicle holding each of those slots (-1: none yet), in the same order.
  std::vector<int> holders(int event) const;
  const DispatchConfig& config() const { return config_; }
  // The slots of events being served or flown to, and the positions of UAVs out of service.
  std::vector<Vec3> claimed_slots(const FleetStatus& fleet) const;

 private:
  struct Entry {
    Event event;
    std::vector<Vec3> slots;
    std::vector<int> holder;                // per slot: the vehicle on it, or -1 (open)
    // Per slot: its travel field, grown as far as the dispatch has needed (kept while queued).
    std::vector<planning::FieldSearch> field;
    int after = -1;  // withdraw(): the event it gives way to, while that one is queued or dispatched
  };
  void insert(Entry entry);
  // The queued or dispatched entry of `event` (ids are unique across both), or nullptr.
  const Entry* find(int event) const;
  Entry* find(int event) { return const_cast<Entry*>(static_cast<const EventHandling*>(this)->find(event)); }
  // Slots where the walls' clearance holds (space_), or, where that leaves no room even with nothing
  // claimed (a narrow passage), anywhere in the free part of the domain (open_): the UAVs then stop at
  // the clearance, within arrival_radius of such a slot.
  std::vector<Vec3> place(const Vec3& centre, int uavs, const std::vector<Vec3>& claimed, double spacing) const;
  Grid grid_;
  FreeSpace space_;
  FreeSpace open_;
  DispatchConfig config_;
  // Grows `search` until `want` of the cells counted in scratch_ (a count per cell) are settled, or until
  // it is complete.
  void grow_until(planning::FieldSearch& search, const std::vector<std::size_t>& cells, std::size_t want);
  planning::TravelField field_;
  std::shared_ptr<const GridGraph> graph_;
  planning::GridComponents components_;
  std::vector<std::uint32_t> scratch_;  // per cell, zero between calls
  std::vector<Entry> queue_;     // waiting for UAVs, in (time, id) order
  std::vector<Entry> assigned_;  // every slot held (kept for reopen and slots())
};

}  // namespace ef::dispatch
