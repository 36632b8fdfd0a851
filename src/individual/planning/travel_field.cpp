// Dijkstra over the planning grid; see travel_field.hpp.
#include "individual/planning/travel_field.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "individual/planning/dijkstra_step.hpp"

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
  OpenList open;
  distance_[source] = 0.0;
  open.emplace(0.0, source);
  while (!open.empty()) {
    const auto [dist, cell] = open.top();
    open.pop();
    if (!settled_[cell]) settle_cell(graph_, cell, dist, distance_, settled_, open);
  }
  return distance_;
}

}  // namespace ef::planning
