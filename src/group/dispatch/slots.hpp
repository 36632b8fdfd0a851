// Where the UAVs of one event go (cli.md, `run`): a lone UAV's goal is the event position; the m UAVs of
// an event take slots evenly spaced on the smallest circle around the event position that keeps them
// `separation` apart. Also the separation of coverage targets (ERRATA.md note 8).
#pragma once

#include <vector>

#include "core/free_space.hpp"
#include "core/grid.hpp"
#include "core/vec.hpp"

namespace ef::dispatch {

// Radius of the smallest circle on which `uavs` evenly spaced points are `separation` apart:
// a chord of 2 pi / m is 2 r sin(pi / m), so r = separation / (2 sin(pi / m)); 0 for m = 1.
double slot_radius(int uavs, double separation);

// The m slots around `centre` in the x-y plane, the first at angle `rotation` (counter-clockwise).
std::vector<Vec3> event_slots(const Vec3& centre, int uavs, double separation, double rotation = 0.0);

// The same on a grid: the circle is turned (in steps of 1/36 of the slot spacing) until every slot lies
// in the domain and in a free cell; if no turn works, the circle grows by 10 % at a time (up to 4 x).
// Empty when nothing fits (the caller rejects the event).
std::vector<Vec3> event_slots(const Grid& grid, const Vec3& centre, int uavs, double separation);

// True when p is inside the grid's domain and not in a blocked cell.
bool free_point(const Grid& grid, const Vec3& p);

// ERRATA note 8: coverage targets closer than `separation` to each other, or to one of the `fixed`
// points (the goals of busy UAVs), are pushed apart until no pair is closer (or `rounds` rounds pass),
// staying in the domain and out of blocked cells. Coincident targets split along deterministic
// directions (golden-angle spaced by index), so nothing divides by zero.
// With `space`, every target is also kept in its clear part (FreeSpace::clamp).
std::vector<Vec3> resolve_separation(std::vector<Vec3> targets, const std::vector<Vec3>& fixed, double separation,
                                     const Grid& grid, int rounds = 200, const FreeSpace* space = nullptr);

// The smallest distance between two targets, or a target and a fixed point (+inf if fewer than 2 points).
double smallest_gap(const std::vector<Vec3>& targets, const std::vector<Vec3>& fixed);

}  // namespace ef::dispatch
