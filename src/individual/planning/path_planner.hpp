// What an Individual System asks of path planning (the paper's Fig. 4, "Path Planning"): a flyable
// path between two points in flight coordinates. The Individual System knows nothing of grids or maps.
#pragma once

#include <vector>

#include "core/vec.hpp"

namespace ef::planning {

class PathPlanner {
 public:
  virtual ~PathPlanner() = default;
  // The waypoints from `from` to `goal` (flight coordinates), first and last being those points; empty
  // when no path exists.
  virtual std::vector<Vec3> plan(const Vec3& from, const Vec3& goal) = 0;
};

}  // namespace ef::planning
