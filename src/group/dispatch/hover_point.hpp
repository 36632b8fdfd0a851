// Where a UAV holds once at its slot (docs/mission.md, "Holding outside the ring"). cli.md fixes
// the slots: the smallest ring that keeps an event's m UAVs `separation` apart, and a UAV has arrived within
// `arrival_radius` of its slot. Parked exactly on such a ring, two neighbours are `separation` apart, inside
// the avoidance's safety distance (separation + margin), so the barrier lets the last UAV close on its slot
// only exponentially slowly (docs/mission.md, "Why 1.4 x was out of reach"). Holding a little outside the
// ring, still within the arrival radius, leaves the last UAV the room the barrier asks for.
#pragma once

#include <vector>

#include "core/free_space.hpp"
#include "core/vec.hpp"

namespace ef::dispatch {

// The point at which a UAV on `slot` of the event at `centre` holds: the slot moved `offset` outwards, away
// from the event's centre, or half that, or the slot itself, whichever comes first that
//  - keeps `wall_room` from every wall of `space` (the domain's sides, blocked cells, obstacle boxes), and
//  - comes no nearer to any point of `others` (the other claimed slots, the event's own included, and the
//    UAVs out of service) than the slot itself is, unless it stays at least `keep` from it.
// A lone UAV's slot is its event's position: it holds there. Deterministic; the slot is returned exactly
// when no move qualifies.
Vec3 hover_point(const FreeSpace& space, const Vec3& centre, const Vec3& slot, const std::vector<Vec3>& others,
                 double offset, double keep, double wall_room);

// True when an event's UAVs may hold outside their slots at all: m >= 2 slots that form one ring about the
// event's centre (each as far from it, to 1e-9: the ring of cli.md, turned or widened), not slots moved one
// by one where events crowd each other or a wall; and no point of `claims` but the event's own slots within
// `reach` of its centre (an event on its own: where others crowd it, its UAVs hold on their slots, as the
// avoidance's tests and campaigns have them).
bool holds_outside(const Vec3& centre, const std::vector<Vec3>& slots, const std::vector<Vec3>& claims, double reach);

// True when no point of `claims` but the event's own `slots` lies within `reach` of its centre.
bool on_its_own(const Vec3& centre, const std::vector<Vec3>& slots, const std::vector<Vec3>& claims, double reach);

}  // namespace ef::dispatch
