// Re-coverage during a mission works on a coarser copy of the coverage problem: a warm-started descent
// after an event needs a few cheap evaluations, not the scenario's full grid (see docs/mission.md).
#pragma once

#include "group/coverage/coverage_problem.hpp"

namespace ef::coverage {

// Cells per dimension of the grid re-coverage runs on (at most).
inline constexpr int kRecoverageCells = 64;

// The same demand on a grid coarser by an integer factor per dimension (the smallest factor >= cells /
// max_cells that divides cells): each coarse cell carries the sum of its fine cells' phi, so every level
// keeps its total rate, and it is blocked only when all of its fine cells are. Under the geodesic
// distance the factor is 2 where cells > max_cells and even, else 1 (a coarser cell would close
// corridors a few cells wide); a coarse cell is blocked when any of its fine cells is (a wall thinner
// than a coarse cell stays a wall; a door or corridor 3 fine cells wide stays open), and the demand of
// its free fine cells moves to the nearest free coarse cell, so every level still keeps its total rate. Returns `fine` unchanged when no dimension has more than max_cells
// cells.
CoverageProblem coarsen(const CoverageProblem& fine, int max_cells = kRecoverageCells);

}  // namespace ef::coverage
