// Fixed-radius neighbour search for a fleet: a uniform grid of cubic cells, stored as a sorted array
// (cell key, vehicle index), so that building is O(n log n), a query visits 27 cells, and every result
// comes out in a deterministic order.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "core/vec.hpp"

namespace ef {

class NeighbourGrid {
 public:
  // Buckets `points` into cells of edge `cell_size` (> 0). Points must be finite.
  void build(std::span<const Vec3> points, double cell_size);
  // Appends to `out` the indices j != self with |points[j] - points[self]| <= radius, radius <= cell_size,
  // in increasing index order.
  void neighbours(std::size_t self, double radius, std::vector<std::size_t>& out) const;
  // The same set as (squared distance, index) pairs, unsorted: one pass, no square root, for callers that
  // rank by distance themselves.
  // Queries for points of one cell share its column look-ups (cached: one querying thread at a time),
  // so querying in `order()` is cheapest.
  void neighbours_by_distance(std::size_t self, double radius, std::vector<std::pair<double, std::size_t>>& out) const;
  // The same into out[0..), which must hold as many entries as there are points; returns the count.
  std::size_t neighbours_by_distance(std::size_t self, double radius, std::pair<double, std::size_t>* out) const;
  // The point indices in cell order (each cell's points together), valid until the next build().
  std::span<const std::pair<std::uint64_t, std::size_t>> order() const { return entries_; }

 private:
  using Key = std::uint64_t;
  Key key_of(std::int64_t x, std::int64_t y, std::int64_t z) const;
  std::array<std::int64_t, 3> cell_of(const Vec3& p) const;

  std::span<const Vec3> points_;
  double cell_size_ = 1.0;
  std::vector<std::pair<Key, std::size_t>> entries_;  // sorted by (key, index)
  // The last queried cell and the entry ranges [first, second) of its 3 x columns.
  mutable bool cached_ = false;
  mutable std::array<std::int64_t, 3> cached_cell_{};
  mutable std::array<std::pair<std::size_t, std::size_t>, 3> columns_{};
};

}  // namespace ef
