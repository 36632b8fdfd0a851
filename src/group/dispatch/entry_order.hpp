// The order in which an event's UAVs go into their slots when they have walled each other in (docs/liveness.md,
// "Entry in order"). Slots by a wall or in a pocket can be closed off by the event's own UAVs: with two
// neighbours parked at their slots and the wall behind, the last slot lies in a gap narrower than the two
// safety distances a UAV needs to pass, and its UAV waits for ever while those already there wait for it.
// The Group System then sends the UAVs in one at a time, in an order in which each slot can still be reached
// past those already parked, the others holding back outside.
//
// Reachable is judged on a local grid about the event: a cell is open when it keeps the walls' clearance
// (FreeSpace::clear) and the safety distance from every parked slot and every other claim; a slot can be reached when an open cell
// within `reach` of it connects to the grid's border (the outside, where the UAVs come from).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "core/free_space.hpp"
#include "core/vec.hpp"

namespace ef::dispatch {

struct EntryConfig {
  double safety = 0.53;  // distance a moving UAV keeps from a parked one: the avoidance's separation + margin (m)
  double reach = 0.1;    // a slot is reached within this distance: the arrival radius (m)
  double cell = 0.025;   // the local grid's cell edge (m)
  double spacing = 0.53;  // hold-back points keep this from each other and from every claim (m)
};

// The most slots an entry order is searched for (the search visits every subset of the slots).
inline constexpr int kMaxEntrySlots = 6;

class EntryMap {
 public:
  // The grid about `centre` reaches `margin` beyond the slot farthest from it. 2-D: the slots' own z is kept.
  // `others`: points held all along (other events' claimed slots, UAVs out of service), closed like parked slots.
  EntryMap(const FreeSpace& space, const Vec3& centre, const std::vector<Vec3>& slots, double margin,
           EntryConfig config = {}, const std::vector<Vec3>& others = {});

  int slot_count() const { return static_cast<int>(slots_.size()); }
  // True when slot j (not in `parked`, a bit mask of slots) can be reached from the border past the parked.
  bool reachable(int j, std::uint32_t parked) const;
  // Waypoints from `from` to slot j past the parked slots: the corners of the grid route, each straight leg
  // open; the last is the slot itself. Just the slot when `from` lies off the grid or nothing open joins it.
  std::vector<Vec3> route(const Vec3& from, int j, std::uint32_t parked) const;
  // Cell centre of (ix, iy), and whether it is open with `parked` held.
  Vec3 point(int ix, int iy) const;
  bool open(int ix, int iy, std::uint32_t parked) const;
  int nx() const { return nx_; }
  int ny() const { return ny_; }

 private:
  int index(int ix, int iy) const { return iy * nx_ + ix; }
  // Breadth-first distances (in cells, 8-neighbour) from the cells within reach of slot j; -1 unreached.
  std::vector<int> distances_from(int j, std::uint32_t parked) const;
  bool leg_open(const Vec3& a, const Vec3& b, std::uint32_t parked) const;
  // The step from (ix, iy) by d lands on an open cell without cutting a corner.
  bool step_open(int ix, int iy, const int (&d)[2], std::uint32_t parked) const;

  const FreeSpace* space_;
  EntryConfig config_;
  std::vector<Vec3> slots_;
  Vec3 origin_ = Vec3::Zero();  // centre of cell (0, 0)
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint8_t> clear_;    // per cell: keeps the walls' clearance
  std::vector<std::uint32_t> near_;    // per cell: bit k set where slot k is within the safety distance
  std::vector<std::uint32_t> goal_;    // per cell: bit k set where the cell is within reach of slot k
};

struct EntryPlan {
  std::vector<int> order;  // every slot once, in the order its UAV goes in
  std::size_t kept = 0;    // the first `kept` of `order` are parked now and stay
};

// An order in which every slot can be reached past those before it, keeping as many of the `parked` slots
// (bit mask: their UAVs are there now) as can stay; nullopt when there is none (or more than kMaxEntrySlots
// slots). Deterministic: the lowest slot index among equals.
std::optional<EntryPlan> plan_entry(const EntryMap& map, std::uint32_t parked);

// Where the UAVs that wait for their turn hold: for each of `from` (their positions) in turn, the point
// nearest it on circles about `centre` at `radius`, `radius` + spacing / 2, ... (four circles, 64 points each)
// that keeps the clearance and `spacing` from every point of `keep_clear` and from the points chosen before;
// the UAV's own position where none does.
std::vector<Vec3> hold_back_points(const FreeSpace& space, const Vec3& centre, double radius,
                                   const std::vector<Vec3>& from, const std::vector<Vec3>& keep_clear,
                                   double spacing);

}  // namespace ef::dispatch
