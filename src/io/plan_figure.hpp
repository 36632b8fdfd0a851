// The figure of `eventfleet plan --out` (the paper's Fig. 6): the grid with its blocked cells and
// each planned path, start (star) to goal (circle), as PNG and SVG.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "core/grid.hpp"

namespace ef::io {

struct PlannedPathFigure {
  std::string id;                               // the vehicle
  std::vector<std::array<double, 2>> points;    // the grid path's cell centres, start to goal
  double length = 0.0;                          // its length (domain units)
};

// Writes DIR/plan.png and DIR/plan.svg (each through a temporary file renamed into place). 2-D grids
// only (a 1-D or 3-D grid throws std::invalid_argument).
void write_plan_figure(const std::filesystem::path& dir, const Grid& grid, const std::vector<PlannedPathFigure>& paths,
                       const std::string& title);

}  // namespace ef::io
