// Where an event's UAVs wait, given the slots other events have claimed (cli.md, "Slots when events
// crowd each other", normative): claimed slots always keep `separation` from each other and from UAVs
// that hold a position; a crowded event's slots move to the nearest positions that keep it, each within
// one separation of its ring, in the free part of the domain; where none exist yet, the event waits.
#pragma once

#include <optional>
#include <vector>

#include "core/free_space.hpp"
#include "core/grid.hpp"
#include "core/vec.hpp"

namespace ef::dispatch {

// The m slots of an event at `centre`, every one in a free cell, at least `separation` from each other and
// from every point of `claimed`, and within one separation of the event's ring (the smallest circle that
// keeps m evenly spaced slots `separation` apart). First the ring itself, turned and then widened by at
// most one separation; failing that, each slot on its own at the nearest such point to its ring place.
// Empty when no such set exists (the event waits until claims are released). Deterministic.
// "Free" is FreeSpace::clear: inside the domain and out of every blocked cell and obstacle box, by the
// space's clearance (the walls the vehicles keep their distance from).
//
// `spacing` (>= separation; default: separation) is kept from every claim and between slots placed one by
// one: the distance at which hovering UAVs rest without their avoidance pushing them apart (its
// separation + margin), so that every UAV can be at its slot at once. The ring keeps its own chord.
std::vector<Vec3> place_slots(const FreeSpace& space, const Vec3& centre, int uavs, double separation,
                              const std::vector<Vec3>& claimed, double spacing = 0.0);

// One slot of a partly held event again (its place is now taken, by a UAV that failed there, say): the point
// nearest `near` within one separation of the event's ring that is clear and `spacing` from every claim
// (the event's other slots included). nullopt when there is none yet. `ring`: the spacing the event's ring
// was placed with (0: separation, cli.md's ring; a faulted scenario's rings are wider).
std::optional<Vec3> replace_slot(const FreeSpace& space, const Vec3& centre, int uavs, double separation,
                                 const std::vector<Vec3>& claimed, double spacing, const Vec3& near,
                                 double ring = 0.0);
// The same with no clearance: free = in the domain and in a free cell.
std::vector<Vec3> place_slots(const Grid& grid, const Vec3& centre, int uavs, double separation,
                              const std::vector<Vec3>& claimed);

// True when every slot is clear, the slots are `separation` apart from each other and from `claimed`
// (the invariant place_slots keeps; also what the tests check it by).
bool slots_keep_separation(const FreeSpace& space, const std::vector<Vec3>& slots, double separation,
                           const std::vector<Vec3>& claimed);
bool slots_keep_separation(const Grid& grid, const std::vector<Vec3>& slots, double separation,
                           const std::vector<Vec3>& claimed);

}  // namespace ef::dispatch
