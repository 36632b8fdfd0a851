// The free part of the domain as walls (issue 11, "walls and the domain are hard limits"): the domain's
// sides, the faces of the blocked cells (scenario.md, "Discretisation": a blocked cell is a solid closed
// square) and the faces of every obstacle box (a no-fly box, even where it covers part of a free cell).
// Vehicles keep `clearance` from every wall: the safety filter's wall barrier, the follower's reference and
// every goal (slots, coverage targets) use this one description.
//
// Only the domain's used dimensions count (x in 1-D, x and y in 2-D): a flight point and its domain point
// give the same answers. The blocked cells' faces that separate a blocked from a free cell are merged along
// one axis into maximal strips (in 2-D, maximal segments), so that a straight wall of blocked cells is one
// wall, not a row of corners.
#pragma once

#include <cstddef>
#include <vector>

#include "core/grid.hpp"
#include "core/vec.hpp"

namespace ef {

class FreeSpace {
 public:
  // The distance to one wall and the unit direction that points away from it, into the free side.
  struct Wall {
    Vec3 normal = Vec3::Zero();
    double distance = 0.0;  // negative where the point is inside a solid or outside the domain
  };

  // No walls: everything is free (clearance 0).
  FreeSpace() = default;
  // The domain and blocked cells of `grid` and the boxes of `obstacles` (domain coordinates). The clearance
  // is capped at 0.4 of the smallest cell edge, so that every free cell centre keeps it from the domain's
  // sides and the blocked cells.
  FreeSpace(const Grid& grid, const std::vector<Box>& obstacles, double clearance);

  bool bounded() const { return dims_ > 0; }
  int dims() const { return dims_; }
  const Grid& grid() const { return grid_; }
  const std::vector<Box>& obstacles() const { return obstacles_; }
  double clearance() const { return clearance_; }

  // Every wall within `reach` of p, nearest first (at most `max_walls`). Inside a solid or outside the
  // domain: only the walls that lead out (the domain sides crossed, the nearest face of the solid).
  void walls_near(const Vec3& p, double reach, std::vector<Wall>& out, std::size_t max_walls) const;
  // The distance from p to the nearest wall, capped at `reach`; negative inside a solid or outside.
  double wall_distance(const Vec3& p, double reach) const;
  // True when p keeps the clearance from every wall.
  bool clear(const Vec3& p) const;
  // The point nearest p that keeps the clearance (p itself when it does): pushed out of the walls it is
  // too close to, or, where that does not settle, the nearest clear free cell centre. Coordinates beyond
  // the domain's dimensions are kept.
  Vec3 clamp(const Vec3& p) const;

  // True when every point of the segment a-b keeps the clearance (checked at points a step s apart,
  // s = min(clearance, 0.1 cell), each against clearance + s / 2: so no point between them is nearer).
  bool segment_clear(const Vec3& a, const Vec3& b) const;

  // True when p lies in a blocked cell or an obstacle box.
  bool in_solid(const Vec3& p) const;

 private:
  // A wall element: an axis-aligned box, flat along `axis` (lo[axis] == hi[axis]).
  struct Face {
    Vec3 lo, hi;
    int axis = 0;
  };
  Vec3 nearest_on(const Face& f, const Vec3& p) const;
  void candidates(const Vec3& p, double reach, std::vector<std::size_t>& ids) const;

  int dims_ = 0;
  Grid grid_;
  bool any_blocked_ = false;  // some cell of grid_ is blocked (else in_solid looks at the boxes alone)
  std::vector<Box> obstacles_;
  double clearance_ = 0.0;
  std::vector<Face> faces_;
  // Faces by bucket (a square of bucket_ metres), for the queries.
  double bucket_ = 1.0;
  std::array<int, 3> buckets_{1, 1, 1};
  std::vector<std::vector<std::size_t>> by_bucket_;
};

}  // namespace ef
