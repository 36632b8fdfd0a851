// The walls of a domain by brute force, for the tests of FreeSpace and of its users: every blocked cell a
// solid closed square (cube, interval; scenario.md, "Geodesic distance"), every obstacle box a solid, the
// domain's sides a wall. No merging and no buckets: each query visits every solid.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/grid.hpp"
#include "core/vec.hpp"

namespace ef::testing_walls {

class BruteWalls {
 public:
  BruteWalls(const Grid& grid, const std::vector<Box>& obstacles) : grid_(grid), dims_(grid.dims()) {
    for (std::size_t c = 0; c < grid.size(); ++c) {
      if (!grid.blocked(c)) continue;
      const auto ijk = grid.coords(c);
      Box b;
      for (int d = 0; d < dims_; ++d) {
        b.min[d] = grid.lo()[static_cast<std::size_t>(d)] + ijk[static_cast<std::size_t>(d)] * grid.cell_size(d);
        b.max[d] = b.min[d] + grid.cell_size(d);
      }
      solids_.push_back(b);
    }
    solids_.insert(solids_.end(), obstacles.begin(), obstacles.end());
  }

  const std::vector<Box>& solids() const { return solids_; }

  // Euclidean distance from p to the closed box b in the used dimensions (0 inside).
  double box_distance(const Box& b, const Vec3& p) const {
    double s = 0.0;
    for (int d = 0; d < dims_; ++d) {
      const double out = std::max({b.min[d] - p[d], 0.0, p[d] - b.max[d]});
      s += out * out;
    }
    return std::sqrt(s);
  }
  bool in_domain(const Vec3& p) const {
    for (int d = 0; d < dims_; ++d)
      if (p[d] < grid_.lo()[static_cast<std::size_t>(d)] || p[d] > grid_.hi()[static_cast<std::size_t>(d)]) return false;
    return true;
  }
  bool in_solid(const Vec3& p) const {
    return std::any_of(solids_.begin(), solids_.end(), [&](const Box& b) { return b.contains(p, dims_); });
  }
  // For p in the domain and outside every solid: the distance to the nearest solid or domain side.
  double distance(const Vec3& p) const {
    double best = std::numeric_limits<double>::infinity();
    for (int d = 0; d < dims_; ++d)
      best = std::min({best, p[d] - grid_.lo()[static_cast<std::size_t>(d)], grid_.hi()[static_cast<std::size_t>(d)] - p[d]});
    for (const Box& b : solids_) best = std::min(best, box_distance(b, p));
    return best;
  }
  // In the domain, outside every solid, and `clearance` (to 1e-9) from every wall.
  bool clear(const Vec3& p, double clearance) const {
    return in_domain(p) && !in_solid(p) && distance(p) >= clearance - 1e-9;
  }
  // The smallest distance to the walls along the segment a-b (samples `step` apart at most); -1 where a
  // sample leaves the domain or enters a solid.
  double segment_distance(const Vec3& a, const Vec3& b, double step) const {
    Vec3 ab = Vec3::Zero();
    for (int d = 0; d < dims_; ++d) ab[d] = b[d] - a[d];
    const int n = std::max(1, static_cast<int>(std::ceil(ab.norm() / step)));
    double best = std::numeric_limits<double>::infinity();
    for (int k = 0; k <= n; ++k) {
      const Vec3 p = a + ab * (static_cast<double>(k) / n);
      if (!in_domain(p) || in_solid(p)) return -1.0;
      best = std::min(best, distance(p));
    }
    return best;
  }

 private:
  Grid grid_;
  int dims_;
  std::vector<Box> solids_;
};

}  // namespace ef::testing_walls
