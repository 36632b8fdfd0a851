// The paths the UAVs fly on the scenario's grid: straight where the grid has line of sight, else the
// line-of-sight shortcut of the shortest grid path (paper section III-B).
#pragma once

#include <memory>
#include <utility>
#include <vector>

#include "core/frame.hpp"
#include "core/free_space.hpp"
#include "core/grid.hpp"
#include "core/vec.hpp"
#include "individual/planning/grid_planner.hpp"
#include "individual/planning/path_planner.hpp"

namespace ef::planning {

// The path a UAV flies from `from` to `goal` (flight coordinates): straight when the grid has line of
// sight between their cells, else the planner's line-of-sight shortcut of the shortest grid path, with
// the first and last points replaced by `from` and `goal` themselves. Empty when no path exists.
//
// With `space`, every segment also keeps the space's clearance from the walls (FreeSpace::segment_clear):
// a straight flight or a shortcut that would pass nearer is replaced by a shortcut of the grid path that
// keeps it (cell centres, each segment as long as the clearance allows), and the legs from `from` and to
// `goal` go through their cells' centres where the direct leg would pass too near.
std::vector<Vec3> plan_flight_path(const Grid& grid, const FlightFrame& frame, GridPlanner& planner, const Vec3& from,
                                   const Vec3& goal, const FreeSpace* space = nullptr);

// plan_flight_path behind the Individual System's planner interface, with one grid planner for its
// users (the searches keep no state between queries, so one planner may serve a whole fleet).
class GridFlightPlanner final : public PathPlanner {
 public:
  GridFlightPlanner(const Grid& grid, const FlightFrame& frame, std::shared_ptr<const FreeSpace> space = nullptr)
      : frame_(frame), planner_(grid), space_(std::move(space)) {}
  std::vector<Vec3> plan(const Vec3& from, const Vec3& goal) override {
    return plan_flight_path(planner_.grid(), frame_, planner_, from, goal, space_.get());
  }

 private:
  FlightFrame frame_;
  GridPlanner planner_;
  std::shared_ptr<const FreeSpace> space_;
};

}  // namespace ef::planning
