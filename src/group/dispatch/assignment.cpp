// Bottleneck and minimum-sum assignment; see assignment.hpp.
#include "group/dispatch/assignment.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace ef::dispatch {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Can every column be matched to its own row using only pairs with cost <= limit? Hopcroft and Karp's
// maximum matching (SIAM J. Comput. 2(4), 1973): O(E sqrt(V)) on the pairs under the limit, which a
// fleet of a thousand needs (one augmenting search per column from scratch was O(V E) and took most
// of a 1000-UAV mission's time). Only the yes or no is used, so the matching found does not matter.
bool perfect_under(const std::vector<std::vector<double>>& cost, std::size_t cols, double limit) {
  const std::size_t rows = cost.size();
  if (cols > rows) return false;
  // The pairs under the limit, column by column (compressed rows of the transposed matrix).
  std::vector<int> start(cols + 1, 0);
  for (const auto& row : cost)
    for (std::size_t c = 0; c < cols; ++c)
      if (row[c] <= limit) ++start[c + 1];
  for (std::size_t c = 0; c < cols; ++c) {
    if (start[c + 1] == 0) return false;  // a column no row can take
    start[c + 1] += start[c];
  }
  std::vector<int> adjacent(static_cast<std::size_t>(start[cols]));
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (std::size_t r = 0; r < rows; ++r)
      for (std::size_t c = 0; c < cols; ++c)
        if (cost[r][c] <= limit) adjacent[static_cast<std::size_t>(fill[c]++)] = static_cast<int>(r);
  }
  std::vector<int> row_of_col(cols, -1), col_of_row(rows, -1);
  // A greedy start: most columns find a free row at once.
  std::size_t matched = 0;
  for (std::size_t c = 0; c < cols; ++c)
    for (int k = start[c]; k < start[c + 1]; ++k) {
      const int r = adjacent[static_cast<std::size_t>(k)];
      if (col_of_row[static_cast<std::size_t>(r)] < 0) {
        col_of_row[static_cast<std::size_t>(r)] = static_cast<int>(c);
        row_of_col[c] = r;
        ++matched;
        break;
      }
    }
  constexpr int kFar = std::numeric_limits<int>::max();
  std::vector<int> layer(cols), queue(cols), next_edge(cols);
  while (matched < cols) {
    // Breadth first from the free columns: layer[c] = length of the shortest alternating path to c.
    std::size_t head = 0, tail = 0;
    for (std::size_t c = 0; c < cols; ++c) {
      layer[c] = row_of_col[c] < 0 ? 0 : kFar;
      if (row_of_col[c] < 0) queue[tail++] = static_cast<int>(c);
    }
    int free_at = kFar;  // the layer at which a free row is first reached
    while (head < tail) {
      const auto c = static_cast<std::size_t>(queue[head++]);
      if (layer[c] >= free_at) continue;
      for (int k = start[c]; k < start[c + 1]; ++k) {
        const int owner = col_of_row[static_cast<std::size_t>(adjacent[static_cast<std::size_t>(k)])];
        if (owner < 0) {
          free_at = std::min(free_at, layer[c] + 1);
        } else if (layer[static_cast<std::size_t>(owner)] == kFar) {
          layer[static_cast<std::size_t>(owner)] = layer[c] + 1;
          queue[tail++] = owner;
        }
      }
    }
    if (free_at == kFar) return false;  // no augmenting path: the matching is maximum and not perfect
    // Depth first along the layers, vertex-disjoint shortest augmenting paths.
    for (std::size_t c = 0; c < cols; ++c) next_edge[c] = start[c];
    struct Augment {
      const std::vector<int>& start;
      const std::vector<int>& adjacent;
      std::vector<int>& layer;
      std::vector<int>& next_edge;
      std::vector<int>& row_of_col;
      std::vector<int>& col_of_row;
      int free_at;
      bool run(std::size_t c) {
        for (int& k = next_edge[c]; k < start[c + 1]; ++k) {
          const int r = adjacent[static_cast<std::size_t>(k)];
          const int owner = col_of_row[static_cast<std::size_t>(r)];
          const bool ends = owner < 0 && layer[c] + 1 == free_at;
          if (ends || (owner >= 0 && layer[static_cast<std::size_t>(owner)] == layer[c] + 1 &&
                       run(static_cast<std::size_t>(owner)))) {
            col_of_row[static_cast<std::size_t>(r)] = static_cast<int>(c);
            row_of_col[c] = r;
            ++k;
            return true;
          }
        }
        layer[c] = kFar;  // a dead end in this phase
        return false;
      }
    } augment{start, adjacent, layer, next_edge, row_of_col, col_of_row, free_at};
    for (std::size_t c = 0; c < cols; ++c)
      if (row_of_col[c] < 0 && augment.run(c)) ++matched;
  }
  return true;
}

}  // namespace

AssignmentResult min_sum_assignment(const std::vector<std::vector<double>>& cost) {
  AssignmentResult result;
  const std::size_t rows = cost.size();
  const std::size_t cols = rows ? cost[0].size() : 0;
  if (cols == 0) {
    result.feasible = true;
    return result;
  }
  if (cols > rows) return result;
  // Forbidden pairs get a finite penalty larger than any feasible total, then are checked afterwards.
  double largest = 0.0;
  for (const auto& row : cost)
    for (double v : row)
      if (std::isfinite(v)) largest = std::max(largest, std::abs(v));
  const double penalty = (largest + 1.0) * static_cast<double>(cols + 1) * 4.0;
  auto a = [&](std::size_t task, std::size_t worker) {
    const double v = cost[worker][task];
    return std::isfinite(v) ? v : penalty;
  };
  // Hungarian method on the cols x rows matrix (tasks x workers), 1-based with a virtual column 0.
  const std::size_t n = cols, m = rows;
  std::vector<double> u(n + 1, 0.0), v(m + 1, 0.0), minv(m + 1);
  std::vector<std::size_t> p(m + 1, 0), way(m + 1, 0);
  std::vector<char> used(m + 1);
  for (std::size_t i = 1; i <= n; ++i) {
    p[0] = i;
    std::size_t j0 = 0;
    std::fill(minv.begin(), minv.end(), kInf);
    std::fill(used.begin(), used.end(), 0);
    do {
      used[j0] = 1;
      const std::size_t i0 = p[j0];
      double delta = kInf;
      std::size_t j1 = 0;
      for (std::size_t j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const double cur = a(i0 - 1, j - 1) - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      for (std::size_t j = 0; j <= m; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const std::size_t j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  result.row_of.assign(cols, -1);
  for (std::size_t j = 1; j <= m; ++j)
    if (p[j] != 0) result.row_of[p[j] - 1] = static_cast<int>(j - 1);
  result.feasible = true;
  for (std::size_t c = 0; c < cols; ++c) {
    const double v2 = cost[static_cast<std::size_t>(result.row_of[c])][c];
    if (!std::isfinite(v2)) result.feasible = false;
    result.total += v2;
    result.bottleneck = std::max(result.bottleneck, v2);
  }
  return result;
}

AssignmentResult bottleneck_assignment(const std::vector<std::vector<double>>& cost) {
  AssignmentResult result;
  const std::size_t rows = cost.size();
  const std::size_t cols = rows ? cost[0].size() : 0;
  if (cols == 0) {
    result.feasible = true;
    return result;
  }
  if (cols > rows) return result;
  // The threshold lies in [lo, hi]: every column needs a row at most lo away (lo = the largest of the
  // columns' smallest costs), and a greedy assignment (each column in turn takes its cheapest free row),
  // when it completes, is a perfect matching within its own largest cost hi. Only the values in
  // between need sorting (at 1000 UAVs, a few instead of a million).
  double lo_bound = 0.0, hi_bound = 0.0;
  {
    std::vector<char> taken(rows, 0);
    bool complete = true;
    for (std::size_t c = 0; c < cols; ++c) {
      double best = kInf, best_free = kInf;
      std::size_t pick = rows;
      for (std::size_t r = 0; r < rows; ++r) {
        const double v = cost[r][c];
        best = std::min(best, v);
        if (!taken[r] && v < best_free) {
          best_free = v;
          pick = r;
        }
      }
      lo_bound = std::max(lo_bound, best);
      if (pick == rows || !std::isfinite(best_free)) {
        complete = false;
      } else {
        taken[pick] = 1;
        hi_bound = std::max(hi_bound, best_free);
      }
    }
    if (!complete) hi_bound = kInf;
  }
  std::vector<double> values;
  for (const auto& row : cost) {
    assert(row.size() == cols);
    for (double v : row)
      if (std::isfinite(v) && v >= lo_bound && v <= hi_bound) values.push_back(v);
  }
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end()), values.end());
  if (values.empty() || !perfect_under(cost, cols, values.back())) return result;
  // The smallest threshold with a perfect matching.
  std::size_t lo = 0, hi = values.size() - 1;
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (perfect_under(cost, cols, values[mid]))
      hi = mid;
    else
      lo = mid + 1;
  }
  const double limit = values[lo];
  std::vector<std::vector<double>> capped = cost;
  for (auto& row : capped)
    for (double& v : row)
      if (!(v <= limit)) v = kInf;
  result = min_sum_assignment(capped);
  assert(result.feasible);
  return result;
}

}  // namespace ef::dispatch
