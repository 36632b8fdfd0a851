// Uniform-grid neighbour search (see neighbour_grid.hpp).
#include "individual/avoidance/neighbour_grid.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>

namespace ef::avoidance {

NeighbourGrid::Key NeighbourGrid::key_of(std::int64_t x, std::int64_t y, std::int64_t z) {
  // 21 bits per axis, offset to be non-negative: fleets span far fewer than 2^20 cells per axis.
  constexpr std::int64_t offset = 1 << 20;
  constexpr std::uint64_t mask = (1u << 21) - 1;
  return ((static_cast<std::uint64_t>(x + offset) & mask) << 42) |
         ((static_cast<std::uint64_t>(y + offset) & mask) << 21) | (static_cast<std::uint64_t>(z + offset) & mask);
}

NeighbourGrid::Cell NeighbourGrid::cell_of(const Vec3& p, double cell_size) {
  return {static_cast<std::int64_t>(std::floor(p.x() / cell_size)),
          static_cast<std::int64_t>(std::floor(p.y() / cell_size)),
          static_cast<std::int64_t>(std::floor(p.z() / cell_size))};
}

bool NeighbourGrid::visits(const Cell& from, Key key) {
  for (std::int64_t dx = -1; dx <= 1; ++dx)
    if (key >= key_of(from[0] + dx, from[1] - 1, from[2] - 1) && key <= key_of(from[0] + dx, from[1] + 1, from[2] + 1))
      return true;
  return false;
}

void NeighbourGrid::build(std::span<const Vec3> points, double cell_size, std::span<const int> ids) {
  assert(cell_size > 0.0 && std::isfinite(cell_size));
  assert(ids.empty() || ids.size() == points.size());
  points_ = points;
  cell_size_ = cell_size;
  entries_.clear();
  entries_.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    assert(points[i].allFinite());
    entries_.emplace_back(key_of(cell_of(points[i], cell_size)), i);
  }
  // Ids that rise with the index (the usual case) order a cell's points as the indices do.
  if (std::is_sorted(ids.begin(), ids.end())) {
    std::sort(entries_.begin(), entries_.end());
  } else {
    std::sort(entries_.begin(), entries_.end(), [&](const auto& a, const auto& b) {
      return a.first < b.first || (a.first == b.first && ids[a.second] < ids[b.second]);
    });
  }
  cached_ = false;
}

void NeighbourGrid::neighbours_by_distance(std::size_t self, double radius,
                                           std::vector<std::pair<double, std::size_t>>& out) const {
  const std::size_t first = out.size();
  out.resize(first + points_.size());
  out.resize(first + neighbours_by_distance(self, radius, out.data() + first));
}

std::size_t NeighbourGrid::neighbours_by_distance(std::size_t self, double radius,
                                                  std::pair<double, std::size_t>* out) const {
  assert(radius <= cell_size_ * (1.0 + 1e-12));
  const Vec3& p = points_[self];
  const auto c = cell_of(p, cell_size_);
  const double radius2 = radius * radius;
  if (!cached_ || c != cached_cell_) {
    // One key range per x column (visits()). Between its ends lie only points of the same x and y within
    // one cell but of other altitudes (none in a flat fleet); the distance test below drops them.
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      const Key low = key_of(c[0] + dx, c[1] - 1, c[2] - 1);
      const Key high = key_of(c[0] + dx, c[1] + 1, c[2] + 1);
      const auto by_key = [](const std::pair<Key, std::size_t>& e, Key k) { return e.first < k; };
      const auto first = std::lower_bound(entries_.begin(), entries_.end(), low, by_key);
      auto last = first;
      while (last != entries_.end() && last->first <= high) ++last;
      columns_[static_cast<std::size_t>(dx + 1)] = {static_cast<std::size_t>(first - entries_.begin()),
                                                    static_cast<std::size_t>(last - entries_.begin())};
    }
    cached_ = true;
    cached_cell_ = c;
  }
  // Branch-free: write every candidate, keep those within the radius.
  std::size_t count = 0;
  for (const auto& [first, last] : columns_)
    for (std::size_t e = first; e < last; ++e) {
      const std::size_t j = entries_[e].second;
      const double d2 = (points_[j] - p).squaredNorm();
      out[count] = {d2, j};
      count += static_cast<std::size_t>((d2 <= radius2) & (j != self));
    }
  return count;
}

void NeighbourGrid::neighbours(std::size_t self, double radius, std::vector<std::size_t>& out) const {
  std::vector<std::pair<double, std::size_t>> found;
  neighbours_by_distance(self, radius, found);
  const std::size_t first = out.size();
  for (const auto& f : found) out.push_back(f.second);
  std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
}

}  // namespace ef::avoidance
