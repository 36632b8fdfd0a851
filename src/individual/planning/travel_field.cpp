// Dijkstra over the planning grid; see travel_field.hpp.
#include "individual/planning/travel_field.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <functional>
#include <queue>
#include <utility>

namespace ef::planning {

TravelField::TravelField(const Grid& grid) : graph_(grid) {
  distance_.assign(grid.size(), unreachable);
  settled_.assign(grid.size(), 0);
}

std::size_t TravelField::nearest_free_cell(const Vec3& p) const {
  const Grid& grid = graph_.grid();
  Vec3 v = Vec3::Zero();
  for (int k = 0; k < grid.dims(); ++k) {
    const double lo = grid.lo()[static_cast<std::size_t>(k)], hi = grid.hi()[static_cast<std::size_t>(k)];
    v[k] = std::clamp(std::isfinite(p[k]) ? p[k] : lo, lo, hi);
  }
  return graph_.nearest_free_cell(v);
}

const std::vector<double>& TravelField::compute(const Vec3& p) { return compute(nearest_free_cell(p)); }

const std::vector<double>& TravelField::compute(std::size_t source) {
  const Grid& grid = graph_.grid();
  std::fill(distance_.begin(), distance_.end(), unreachable);
  std::fill(settled_.begin(), settled_.end(), std::uint8_t{0});
  if (source >= grid.size() || grid.blocked(source)) return distance_;
  using Entry = std::pair<double, std::size_t>;  // (distance, cell): ties settle by cell index
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  distance_[source] = 0.0;
  open.emplace(0.0, source);
  while (!open.empty()) {
    const auto [dist, cell] = open.top();
    open.pop();
    if (settled_[cell]) continue;
    settled_[cell] = 1;
    const Cell c = grid.coords(cell);
    for (const GridMove& move : graph_.moves()) {
      if (!graph_.allowed(c, move)) continue;
      const std::size_t ti = grid.index(c[0] + move.offset[0], c[1] + move.offset[1], c[2] + move.offset[2]);
      if (settled_[ti]) continue;
      const double nd = dist + move.length;
      if (nd < distance_[ti]) {
        distance_[ti] = nd;
        open.emplace(nd, ti);
      }
    }
  }
  return distance_;
}

}  // namespace ef::planning
