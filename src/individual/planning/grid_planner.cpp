// Grid A* (Hart, Nilsson, Raphael 1968) and Jump Point Search (Harabor & Grastien, AAAI 2011; the
// no-corner-cutting rules of ICAPS 2014) on the normative planning grid of scenario.md.
//
// Lengths are searched as integers. Each step class (the set of axes a step moves along, up to 7 in
// 3-D) has a true length sqrt(sum of squared cell sizes); the planner quantises it to an integer
// number of quanta, quantum = (longest step) / 2^36. Integer sums make the order of lengths and, more
// importantly, the equality of lengths exact and independent of summation order, which the paper's
// tie-break (ERRATA note 10) needs: A* runs on the pair (length, overlap) ordered lexicographically.
// On isotropic grids two paths have equal true length iff they have the same number of steps of each
// class (1, sqrt 2 and sqrt 3 are linearly independent over the rationals), and then their quantised
// lengths are equal too, so ties are exact. Distinct true lengths stay distinct: a path's quantisation
// error is below 2^-37 of its length, while distinct octile lengths of paths up to 10^5 steps differ by
// more than 1/(3 N^2) of the length. On anisotropic grids, lengths equal only through a rational
// relation between cell sizes may differ by a few quanta; no path is then longer than the shortest by
// more than that (about 1e-11 of its length). Reported lengths are recomputed in floating point from
// the step counts, so they carry no quantisation error.
#include "individual/planning/grid_planner.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdlib>
#include <limits>

#include <fmt/format.h>

#include "core/error.hpp"
#include "individual/planning/line_of_sight.hpp"

namespace ef::planning {

namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

int sign(std::int64_t v) { return (v > 0) - (v < 0); }

std::string cell_text(const Cell& c, int dims) {
  if (dims == 1) return fmt::format("({})", c[0]);
  if (dims == 2) return fmt::format("({}, {})", c[0], c[1]);
  return fmt::format("({}, {}, {})", c[0], c[1], c[2]);
}

std::string point_text(const Vec3& p, int dims) {
  if (dims == 1) return fmt::format("({})", p[0]);
  if (dims == 2) return fmt::format("({}, {})", p[0], p[1]);
  return fmt::format("({}, {}, {})", p[0], p[1], p[2]);
}

// Step-class counts of the straight or diagonal segment from a to b (cells on one line).
void add_segment_counts(const Cell& a, const Cell& b, std::array<std::int64_t, 8>& counts) {
  int mask = 0;
  std::int64_t steps = 0;
  for (int d = 0; d < 3; ++d) {
    const std::int64_t diff = std::llabs(static_cast<std::int64_t>(b[d]) - a[d]);
    if (diff != 0) {
      mask |= 1 << d;
      steps = std::max(steps, diff);
    }
  }
  counts[static_cast<std::size_t>(mask)] += steps;
}

}  // namespace

PaddedLayout::PaddedLayout(const Grid& grid) : dims(grid.dims()), cells(grid.cells()) {
  std::int64_t s = 1;
  for (int d = 0; d < 3; ++d) {
    if (d < dims) {
      stride[d] = s;
      s *= cells[d] + 2;
    } else {
      stride[d] = 0;
    }
  }
  size = static_cast<std::size_t>(s);
}

Cell PaddedLayout::cell(std::size_t padded) const {
  Cell c{0, 0, 0};
  auto rest = static_cast<std::int64_t>(padded);
  for (int d = dims - 1; d >= 0; --d) {
    c[d] = static_cast<int>(rest / stride[d]) - 1;
    rest %= stride[d];
  }
  return c;
}

Reservations::Reservations(const Grid& grid) : layout_(grid), counts_(layout_.size, 0) {}

void Reservations::add_cell(const Cell& c, std::uint32_t times) {
  for (int d = 0; d < layout_.dims; ++d) assert(c[d] >= 0 && c[d] < layout_.cells[d]);
  counts_[layout_.index(c)] += times;
}

void Reservations::add_path(const std::vector<Cell>& path) {
  for (const Cell& c : path) add_cell(c);
}

void Reservations::clear() { std::fill(counts_.begin(), counts_.end(), 0u); }

GridPlanner::GridPlanner(const Grid& grid) : graph_(grid), layout_(grid) {
  const int dims = grid.dims();
  assert(dims >= 1 && dims <= 3);
  // Node ids are 32-bit; kNone is reserved.
  assert(layout_.size < static_cast<std::size_t>(kNone));

  free_.assign(layout_.size, 0);
  for (std::size_t idx = 0; idx < grid.size(); ++idx) {
    const auto c = grid.coords(idx);
    free_[layout_.index(c)] = grid.blocked(idx) ? 0 : 1;
  }

  // The grid graph's true step lengths, quantised.
  double longest = 0.0;
  for (int mask = 1; mask < 8; ++mask) longest = std::max(longest, graph_.step_length(mask));
  assert(longest > 0.0 && std::isfinite(longest));
  quantum_ = longest / 68719476736.0;  // 2^36
  for (int mask = 1; mask < 8; ++mask)
    class_cost_[static_cast<std::size_t>(mask)] = std::llround(graph_.step_length(mask) / quantum_);

  // The grid graph's moves as padded index offsets. The corner rule becomes a list of cells to find
  // free: the target first, then the move's corners (the padding makes bounds checks unnecessary).
  for (const GridMove& move : graph_.moves()) {
    const auto offset = [&](const Cell& c) {
      return c[0] * layout_.stride[0] + c[1] * layout_.stride[1] + c[2] * layout_.stride[2];
    };
    Direction dir;
    dir.step = move.offset;
    dir.delta = offset(move.offset);
    dir.cost = class_cost_[static_cast<std::size_t>(move.axes)];
    dir.check_delta[static_cast<std::size_t>(dir.checks++)] = dir.delta;
    for (int k = 0; k < move.corner_count; ++k)
      dir.check_delta[static_cast<std::size_t>(dir.checks++)] = offset(move.corners[static_cast<std::size_t>(k)]);
    directions_.push_back(dir);
  }

  jps_ok_ = dims == 2 && class_cost_[1] == class_cost_[2];

  stamp_.assign(layout_.size, 0);
  closed_.assign(layout_.size, 0);
  g_.assign(layout_.size, 0);
  overlap_.assign(layout_.size, 0);
  parent_.assign(layout_.size, kNone);
}

Grid grid_from_movingai(const MovingAiMap& map) {
  Grid grid(2, {0.0, 0.0, 0.0}, {static_cast<double>(map.width), static_cast<double>(map.height), 0.0},
            {map.width, map.height, 1});
  for (int y = 0; y < map.height; ++y)
    for (int x = 0; x < map.width; ++x)
      if (!map.free(x, y)) grid.set_blocked(grid.index(x, y), true);
  return grid;
}

void GridPlanner::check_cell(const Cell& c, std::string_view what) const {
  const int dims = grid().dims();
  for (int d = 0; d < 3; ++d) {
    const int limit = d < dims ? grid().cells()[d] : 1;
    if (c[d] < 0 || c[d] >= limit) {
      if (dims == 1) throw PlanningError(fmt::format("{}: cell {} is outside the grid of {} cells", what, cell_text(c, dims), grid().cells()[0]));
      if (dims == 2)
        throw PlanningError(fmt::format("{}: cell {} is outside the grid of {} x {} cells", what, cell_text(c, dims),
                                     grid().cells()[0], grid().cells()[1]));
      throw PlanningError(fmt::format("{}: cell {} is outside the grid of {} x {} x {} cells", what, cell_text(c, dims),
                                   grid().cells()[0], grid().cells()[1], grid().cells()[2]));
    }
  }
  if (!free_[layout_.index(c)]) throw PlanningError(fmt::format("{}: cell {} is blocked", what, cell_text(c, dims)));
}

Cell GridPlanner::snap(const Vec3& p, std::string_view what) const {
  const int dims = grid().dims();
  for (int d = 0; d < dims; ++d)
    if (!std::isfinite(p[d])) throw PlanningError(fmt::format("{}: coordinate {} is not a finite number", what, d + 1));
  const auto cell = grid().cell_of(p);
  if (!cell) {
    std::string box;
    for (int d = 0; d < dims; ++d) box += fmt::format("{}[{}, {}]", d ? " x " : "", grid().lo()[d], grid().hi()[d]);
    throw PlanningError(fmt::format("{}: point {} is outside the domain {}", what, point_text(p, dims), box));
  }
  if (!free_[layout_.index(*cell)])
    throw PlanningError(fmt::format("{}: point {} lies in blocked cell {}", what, point_text(p, dims), cell_text(*cell, dims)));
  return *cell;
}

double GridPlanner::grid_path_length(const std::vector<Cell>& cells) const {
  std::array<std::int64_t, 8> counts{};
  for (std::size_t i = 1; i < cells.size(); ++i) add_segment_counts(cells[i - 1], cells[i], counts);
  double length = 0.0;
  for (std::size_t mask = 1; mask < 8; ++mask) length += static_cast<double>(counts[mask]) * graph_.step_length(static_cast<int>(mask));
  return length;
}

// Octile distance and its 3-D, anisotropic form: the length of the shortest path in the grid with no
// obstacles. Sorting the axes by how far they must go (n0 >= n1 >= n2), it moves n2 steps along all
// three, n1 - n2 along the first two and n0 - n1 along the first. That this chain is shortest follows
// from submodularity of S -> sqrt(sum_{d in S} s_d^2): replacing two steps with axis sets A, B by A u B
// and A n B never lengthens a path. Being a graph distance it is admissible and consistent.
std::int64_t GridPlanner::heuristic(const Cell& a, const Cell& b) const {
  std::array<std::pair<int, int>, 3> axes{};
  for (int d = 0; d < 3; ++d) axes[static_cast<std::size_t>(d)] = {std::abs(a[d] - b[d]), d};
  if (axes[0].first < axes[1].first) std::swap(axes[0], axes[1]);
  if (axes[1].first < axes[2].first) std::swap(axes[1], axes[2]);
  if (axes[0].first < axes[1].first) std::swap(axes[0], axes[1]);
  const int m0 = 1 << axes[0].second, m1 = m0 | (1 << axes[1].second), m2 = 7;
  return static_cast<std::int64_t>(axes[2].first) * class_cost_[m2] +
         static_cast<std::int64_t>(axes[1].first - axes[2].first) * class_cost_[static_cast<std::size_t>(m1)] +
         static_cast<std::int64_t>(axes[0].first - axes[1].first) * class_cost_[static_cast<std::size_t>(m0)];
}

void GridPlanner::next_generation() {
  if (++generation_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0u);
    std::fill(closed_.begin(), closed_.end(), 0u);
    generation_ = 1;
  }
  heap_.clear();
  last_expanded_ = 0;
}

namespace {
// Heap order: smaller f first; then less overlap; then deeper nodes (larger g).
struct LowerPriority {
  template <class E>
  bool operator()(const E& a, const E& b) const {
    if (a.f != b.f) return a.f > b.f;
    if (a.overlap != b.overlap) return a.overlap > b.overlap;
    return a.g < b.g;
  }
};
}  // namespace

void GridPlanner::push(const HeapEntry& e) {
  heap_.push_back(e);
  std::push_heap(heap_.begin(), heap_.end(), LowerPriority{});
}

GridPlanner::HeapEntry GridPlanner::pop() {
  std::pop_heap(heap_.begin(), heap_.end(), LowerPriority{});
  HeapEntry e = heap_.back();
  heap_.pop_back();
  return e;
}

// A* on (length, overlap) lexicographic (ERRATA note 10). The heuristic is (octile, 0): consistent
// in the lexicographic order because overlap costs are never negative, so each node is expanded once.
template <bool WithOverlap>
bool GridPlanner::astar(std::size_t start, std::size_t goal, const std::uint32_t* counts) {
  const Cell goal_cell = layout_.cell(goal);
  const std::uint32_t gen = generation_;
  stamp_[start] = gen;
  g_[start] = 0;
  overlap_[start] = 0;
  parent_[start] = static_cast<std::uint32_t>(start);
  push({heuristic(layout_.cell(start), goal_cell), 0, 0, static_cast<std::uint32_t>(start)});
  while (!heap_.empty()) {
    const HeapEntry top = pop();
    const std::size_t node = top.node;
    if (closed_[node] == gen) continue;  // a stale entry: the node was closed with a better key
    closed_[node] = gen;
    ++last_expanded_;
    if (node == goal) return true;
    const Cell here = layout_.cell(node);
    const std::int64_t g_here = g_[node];
    const std::uint32_t ov_here = WithOverlap ? overlap_[node] : 0;
    for (const Direction& dir : directions_) {
      const std::size_t next = static_cast<std::size_t>(static_cast<std::int64_t>(node) + dir.delta);
      bool legal = true;
      for (int c = 0; c < dir.checks; ++c)
        if (!free_[static_cast<std::size_t>(static_cast<std::int64_t>(node) + dir.check_delta[static_cast<std::size_t>(c)])]) {
          legal = false;
          break;
        }
      if (!legal || closed_[next] == gen) continue;
      const std::int64_t g_next = g_here + dir.cost;
      const std::uint32_t ov_next = WithOverlap ? ov_here + counts[next] : 0;
      if (stamp_[next] == gen) {
        if (g_next > g_[next]) continue;
        if (g_next == g_[next] && (!WithOverlap || ov_next >= overlap_[next])) continue;
      }
      stamp_[next] = gen;
      g_[next] = g_next;
      overlap_[next] = ov_next;
      parent_[next] = static_cast<std::uint32_t>(node);
      const Cell there{here[0] + dir.step[0], here[1] + dir.step[1], here[2] + dir.step[2]};
      push({g_next + heuristic(there, goal_cell), g_next, ov_next, static_cast<std::uint32_t>(next)});
    }
  }
  return false;
}

// Straight jump from `from` along `delta` (padded offset); `side` is the perpendicular offset.
// Stops at the goal or at a cell with a forced neighbour: with no corner cutting, moving east into x,
// the cell north of x is forced when the cell north of x's predecessor is blocked and north of x is
// free (the predecessor cannot reach it diagonally); likewise south.
std::size_t GridPlanner::jump_straight(std::size_t from, std::int64_t delta, std::int64_t side,
                                       std::size_t goal) const {
  auto x = static_cast<std::int64_t>(from);
  const auto* f = free_.data();
  for (;;) {
    x += delta;
    if (!f[x]) return kNone;
    if (static_cast<std::size_t>(x) == goal) return static_cast<std::size_t>(x);
    if ((!f[x - delta + side] && f[x + side]) || (!f[x - delta - side] && f[x - side]))
      return static_cast<std::size_t>(x);
  }
}

// Diagonal jump: each step needs both cells beside it free (no corner cutting), so a diagonal move
// has no forced neighbours; it stops where a straight jump along either component finds a jump point.
std::size_t GridPlanner::jump_diagonal(std::size_t from, std::int64_t dx, std::int64_t dy, std::size_t goal) const {
  auto x = static_cast<std::int64_t>(from);
  const auto* f = free_.data();
  const std::int64_t sx = std::abs(dy), sy = std::abs(dx);  // side offsets of the straight jumps
  for (;;) {
    if (!f[x + dx] || !f[x + dy] || !f[x + dx + dy]) return kNone;
    x += dx + dy;
    if (static_cast<std::size_t>(x) == goal) return static_cast<std::size_t>(x);
    if (jump_straight(static_cast<std::size_t>(x), dx, sx, goal) != kNone ||
        jump_straight(static_cast<std::size_t>(x), dy, sy, goal) != kNone)
      return static_cast<std::size_t>(x);
  }
}

bool GridPlanner::jps(std::size_t start, std::size_t goal) {
  assert(jps_ok_);
  const Cell goal_cell = layout_.cell(goal);
  const std::uint32_t gen = generation_;
  const std::int64_t row = layout_.stride[1];
  // 2-D shortcuts of PaddedLayout::cell and heuristic (isotropic octile), on the hot path.
  const auto decode = [row](std::size_t idx) {
    const auto y = static_cast<std::int64_t>(idx) / row;
    return Cell{static_cast<int>(static_cast<std::int64_t>(idx) - y * row) - 1, static_cast<int>(y) - 1, 0};
  };
  const std::int64_t straight = class_cost_[1], diagonal = class_cost_[3];
  const auto octile = [&](const Cell& c) {
    const std::int64_t dx = std::abs(c[0] - goal_cell[0]), dy = std::abs(c[1] - goal_cell[1]);
    return std::min(dx, dy) * diagonal + (std::max(dx, dy) - std::min(dx, dy)) * straight;
  };
  stamp_[start] = gen;
  g_[start] = 0;
  parent_[start] = static_cast<std::uint32_t>(start);
  push({octile(decode(start)), 0, 0, static_cast<std::uint32_t>(start)});
  std::array<std::array<int, 2>, 8> dirs{};
  while (!heap_.empty()) {
    const HeapEntry top = pop();
    const std::size_t node = top.node;
    if (closed_[node] == gen) continue;
    closed_[node] = gen;
    ++last_expanded_;
    if (node == goal) return true;
    const Cell here = decode(node);
    const auto n = static_cast<std::int64_t>(node);
    int count = 0;
    if (parent_[node] == node) {
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if (dx || dy) dirs[static_cast<std::size_t>(count++)] = {dx, dy};
    } else {
      const Cell from = decode(parent_[node]);
      const int px = sign(here[0] - from[0]), py = sign(here[1] - from[1]);
      if (px != 0 && py != 0) {
        dirs[0] = {px, 0};
        dirs[1] = {0, py};
        dirs[2] = {px, py};
        count = 3;
      } else if (px != 0) {
        dirs[static_cast<std::size_t>(count++)] = {px, 0};
        for (int s = -1; s <= 1; s += 2)
          if (!free_[static_cast<std::size_t>(n - px + s * row)] && free_[static_cast<std::size_t>(n + s * row)]) {
            dirs[static_cast<std::size_t>(count++)] = {0, s};
            dirs[static_cast<std::size_t>(count++)] = {px, s};
          }
      } else {
        dirs[static_cast<std::size_t>(count++)] = {0, py};
        for (int s = -1; s <= 1; s += 2)
          if (!free_[static_cast<std::size_t>(n - py * row + s)] && free_[static_cast<std::size_t>(n + s)]) {
            dirs[static_cast<std::size_t>(count++)] = {s, 0};
            dirs[static_cast<std::size_t>(count++)] = {s, py};
          }
      }
    }
    for (int i = 0; i < count; ++i) {
      const int dx = dirs[static_cast<std::size_t>(i)][0], dy = dirs[static_cast<std::size_t>(i)][1];
      std::size_t jump;
      if (dx != 0 && dy != 0)
        jump = jump_diagonal(node, dx, dy * row, goal);
      else if (dx != 0)
        jump = jump_straight(node, dx, row, goal);
      else
        jump = jump_straight(node, dy * row, 1, goal);
      if (jump == kNone || closed_[jump] == gen) continue;
      const Cell there = decode(jump);
      const int steps = std::max(std::abs(there[0] - here[0]), std::abs(there[1] - here[1]));
      const int mask = (dx != 0) | ((dy != 0) << 1);
      const std::int64_t g_next = g_[node] + steps * class_cost_[static_cast<std::size_t>(mask)];
      if (stamp_[jump] == gen && g_next >= g_[jump]) continue;
      stamp_[jump] = gen;
      g_[jump] = g_next;
      parent_[jump] = static_cast<std::uint32_t>(node);
      push({g_next + octile(there), g_next, 0, static_cast<std::uint32_t>(jump)});
    }
  }
  return false;
}

bool GridPlanner::run_search(const Cell& start, const Cell& goal, const Reservations* reserved, SearchKind search) {
  check_cell(start, "start");
  check_cell(goal, "goal");
  if (reserved) assert(reserved->layout().size == layout_.size);
  next_generation();
  const std::size_t s = layout_.index(start), t = layout_.index(goal);
  if (reserved) return astar<true>(s, t, reserved->padded_counts().data());
  if (search == SearchKind::jps || (search == SearchKind::automatic && jps_ok_)) {
    assert(jps_ok_ && "JPS needs an isotropic 2-D grid");
    return jps(s, t);
  }
  return astar<false>(s, t, nullptr);
}

// Parent links join jump points (or neighbours) by straight or diagonal segments; fill in every cell.
std::vector<Cell> GridPlanner::reconstruct(std::size_t start, std::size_t goal) const {
  std::vector<Cell> corners;
  for (std::size_t node = goal;; node = parent_[node]) {
    corners.push_back(layout_.cell(node));
    if (node == start) break;
  }
  std::reverse(corners.begin(), corners.end());
  std::vector<Cell> cells;
  cells.push_back(corners.front());
  for (std::size_t i = 1; i < corners.size(); ++i) {
    Cell c = corners[i - 1];
    const Cell& to = corners[i];
    const Cell unit{sign(to[0] - c[0]), sign(to[1] - c[1]), sign(to[2] - c[2])};
    while (c != to) {
      for (int d = 0; d < 3; ++d) c[d] += unit[d];
      cells.push_back(c);
    }
  }
  return cells;
}

PlanResult GridPlanner::plan(const Cell& start, const Cell& goal, const Reservations* reserved,
                             const PlanOptions& options) {
  PlanResult result;
  result.found = run_search(start, goal, reserved, options.search);
  result.expanded = last_expanded_;
  if (!result.found) return result;
  result.cells = reconstruct(layout_.index(start), layout_.index(goal));
  result.grid_length = grid_path_length(result.cells);
  if (reserved)
    for (std::size_t i = 1; i < result.cells.size(); ++i) result.overlap += reserved->count(result.cells[i]);
  if (options.shortcut) {
    result.waypoints = shortcut_path(graph_.grid(), result.cells);
    result.shortened_length = polyline_length(graph_.grid(), result.waypoints);
  }
  return result;
}

PlanResult GridPlanner::plan(const Vec3& start, const Vec3& goal, const Reservations* reserved,
                             const PlanOptions& options) {
  return plan(snap(start, "start"), snap(goal, "goal"), reserved, options);
}

std::optional<double> GridPlanner::path_length(const Cell& start, const Cell& goal, SearchKind search) {
  if (!run_search(start, goal, nullptr, search)) return std::nullopt;
  const std::size_t s = layout_.index(start);
  std::array<std::int64_t, 8> counts{};
  for (std::size_t node = layout_.index(goal); node != s; node = parent_[node])
    add_segment_counts(layout_.cell(parent_[node]), layout_.cell(node), counts);
  double length = 0.0;
  for (std::size_t mask = 1; mask < 8; ++mask) length += static_cast<double>(counts[mask]) * graph_.step_length(static_cast<int>(mask));
  return length;
}

}  // namespace ef::planning
