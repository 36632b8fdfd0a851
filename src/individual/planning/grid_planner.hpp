// Path planning on the scenario's grid (the paper's section III-B): A* with the paper's
// equal-length tie-break, Jump Point Search where it preserves optimality, and the Moving AI bridge.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "core/grid.hpp"
#include "core/grid_graph.hpp"
#include "core/movingai.hpp"
#include "core/vec.hpp"

namespace ef::planning {

using ef::Cell;

// The padded cell layout the planner searches: every used dimension gets one blocked cell on
// each side, so a neighbour index never needs a bounds check.
struct PaddedLayout {
  int dims = 0;
  std::array<int, 3> cells{1, 1, 1};            // unpadded cells per dimension
  std::array<std::int64_t, 3> stride{0, 0, 0};  // padded index stride per dimension (0 if unused)
  std::size_t size = 0;                         // padded cell count

  explicit PaddedLayout(const Grid& grid);
  PaddedLayout() = default;
  std::size_t index(const Cell& c) const {
    std::int64_t idx = 0;
    for (int d = 0; d < dims; ++d) idx += (c[d] + 1) * stride[d];
    return static_cast<std::size_t>(idx);
  }
  Cell cell(std::size_t padded) const;
};

// The paper's tie-break input: how many paths already planned in this round pass through each cell.
class Reservations {
 public:
  explicit Reservations(const Grid& grid);
  // Counts every cell of `path` once more.
  void add_path(const std::vector<Cell>& path);
  void add_cell(const Cell& c, std::uint32_t times = 1);
  void clear();
  std::uint32_t count(const Cell& c) const { return counts_[layout_.index(c)]; }
  const PaddedLayout& layout() const { return layout_; }
  // Per padded cell, for the planner.
  const std::vector<std::uint32_t>& padded_counts() const { return counts_; }

 private:
  PaddedLayout layout_;
  std::vector<std::uint32_t> counts_;
};

enum class SearchKind {
  automatic,  // JPS on isotropic 2-D grids without reservations, A* otherwise
  astar,      // plain A* (also used whenever reservations are given)
  jps,        // Jump Point Search; only valid on isotropic 2-D grids without reservations
};

struct PlanOptions {
  SearchKind search = SearchKind::automatic;
  // Also compute the line-of-sight shortcut of the grid path (PlanResult::waypoints).
  bool shortcut = true;
};

struct PlanResult {
  bool found = false;             // false: the goal is unreachable (an ordinary outcome)
  std::vector<Cell> cells;        // the grid path, start to goal, every step between neighbouring cells
  double grid_length = 0.0;       // length of `cells` in domain units (sum of true step lengths)
  std::vector<Cell> waypoints;    // the shortcut path: the turning cells a straight flight must keep
  double shortened_length = 0.0;  // length of `waypoints` (straight segments between cell centres)
  std::uint64_t overlap = 0;      // sum of reservation counts over the cells entered after the start
  std::size_t expanded = 0;       // search nodes expanded
};

// A* on one grid. Holds its scratch (generation-stamped), so repeated queries allocate nothing
// beyond the heap's growth. Not thread-safe: use one planner per thread.
// Memory: 25 bytes per padded cell, allocated once at construction (a 200 x 200 grid: 1 MB); a query
// writes only the cells it touches (a stale generation stamp means "untouched"), and its heap holds
// only touched cells, so a query's time and extra memory are proportional to the cells it touches.
// Typical use by the mission: one planner per grid, then for each UAV of a round
//   PlanResult r = planner.plan(start_cell, goal_cell, &reservations); reservations.add_path(r.cells);
// and for dispatch the cheaper planner.path_length(start_cell, goal_cell) (travel distance).
class GridPlanner {
 public:
  explicit GridPlanner(const Grid& grid);

  // Shortest grid path between two free cells. Among shortest paths, the one with the least
  // reservation overlap (ERRATA note 10: a tie-break, never a longer path). Throws InputError
  // for a start or goal outside the grid or in a blocked cell.
  PlanResult plan(const Cell& start, const Cell& goal, const Reservations* reserved = nullptr,
                  const PlanOptions& options = {});
  // The same between domain points, snapped to their cells (Grid::cell_of).
  PlanResult plan(const Vec3& start, const Vec3& goal, const Reservations* reserved = nullptr,
                  const PlanOptions& options = {});

  // Shortest grid path length only (the travel distance for dispatch); nullopt when unreachable.
  std::optional<double> path_length(const Cell& start, const Cell& goal, SearchKind search = SearchKind::automatic);

  // The cell containing p; InputError naming `what` when p is outside the domain or blocked.
  Cell snap(const Vec3& p, std::string_view what) const;

  const Grid& grid() const { return graph_.grid(); }
  const GridGraph& graph() const { return graph_; }
  const PaddedLayout& layout() const { return layout_; }
  // True when JPS preserves optimality here (2-D, equal cell sizes).
  bool jps_applicable() const { return jps_ok_; }
  // Step length from cell a to a neighbouring cell b (domain units).
  double step_length(const Cell& a, const Cell& b) const { return graph_.step_length(a, b); }
  // Length of a grid path in domain units.
  double grid_path_length(const std::vector<Cell>& cells) const;
  // Nodes expanded by the last query.
  std::size_t last_expanded() const { return last_expanded_; }

 private:
  struct Direction {
    std::int64_t delta = 0;                   // padded index offset of the target
    std::array<int, 3> step{0, 0, 0};         // cell offset
    std::int64_t cost = 0;                    // quantised length
    int checks = 0;                           // cells of the step's bounding box besides source
    std::array<std::int64_t, 7> check_delta{};  // their offsets (the target first)
  };
  struct HeapEntry {
    std::int64_t f;
    std::int64_t g;
    std::uint32_t overlap;
    std::uint32_t node;
  };

  void check_cell(const Cell& c, std::string_view what) const;
  void next_generation();
  std::int64_t heuristic(const Cell& a, const Cell& b) const;
  template <bool WithOverlap>
  bool astar(std::size_t start, std::size_t goal, const std::uint32_t* counts);
  bool jps(std::size_t start, std::size_t goal);
  std::size_t jump_straight(std::size_t from, std::int64_t delta, std::int64_t side, std::size_t goal) const;
  std::size_t jump_diagonal(std::size_t from, std::int64_t dx, std::int64_t dy, std::size_t goal) const;
  void push(const HeapEntry& e);
  HeapEntry pop();
  std::vector<Cell> reconstruct(std::size_t start, std::size_t goal) const;
  bool run_search(const Cell& start, const Cell& goal, const Reservations* reserved, SearchKind search);

  GridGraph graph_;  // the moves, their lengths and the corner rule
  PaddedLayout layout_;
  bool jps_ok_ = false;
  std::vector<std::uint8_t> free_;  // padded; border cells blocked
  std::vector<Direction> directions_;
  std::array<std::int64_t, 8> class_cost_{};  // quantised length of a step moving along the axes in the bit mask
  double quantum_ = 1.0;                      // domain units per quantised unit

  // Scratch, valid where stamp_ == generation_.
  std::uint32_t generation_ = 0;
  std::vector<std::uint32_t> stamp_, closed_;
  std::vector<std::int64_t> g_;
  std::vector<std::uint32_t> overlap_;
  std::vector<std::uint32_t> parent_;
  std::vector<HeapEntry> heap_;
  std::size_t last_expanded_ = 0;
};

// The grid of a Moving AI map: cell (x, y) is column x, row y, cell size 1.
Grid grid_from_movingai(const MovingAiMap& map);

}  // namespace ef::planning
