// Fixed-radius neighbour search for a fleet: a uniform grid of cubic cells, stored as an array of (cell
// key, vehicle index) sorted by key, then id, so that building is O(n log n), a query visits 27 cells,
// and every result comes out in a deterministic order.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "core/vec.hpp"

namespace ef::avoidance {

class NeighbourGrid {
 public:
  using Key = std::uint64_t;
  using Cell = std::array<std::int64_t, 3>;

  // Buckets `points` into cells of edge `cell_size` (> 0). Points must be finite. ids (empty: the index is
  // the id; else one per point, distinct) order the points of one cell.
  void build(std::span<const Vec3> points, double cell_size, std::span<const int> ids = {});
  // Appends to `out` the indices j != self with |points[j] - points[self]| <= radius, radius <= cell_size,
  // in increasing index order.
  void neighbours(std::size_t self, double radius, std::vector<std::size_t>& out) const;
  // The same set as (squared distance, index) pairs, unsorted: one pass, no square root, for callers that
  // rank by distance themselves. They come in query order: by (cell key, id), see visits().
  // Queries for points of one cell share its column look-ups (cached: one querying thread at a time),
  // so querying in `order()` is cheapest.
  void neighbours_by_distance(std::size_t self, double radius, std::vector<std::pair<double, std::size_t>>& out) const;
  // The same into out[0..), which must hold as many entries as there are points; returns the count.
  std::size_t neighbours_by_distance(std::size_t self, double radius, std::pair<double, std::size_t>* out) const;
  // The point indices in cell order (each cell's points together), valid until the next build().
  std::span<const std::pair<Key, std::size_t>> order() const { return entries_; }

  // The cell of p for cells of edge cell_size, and its key: keys order the cells x first, then y, then z.
  static Cell cell_of(const Vec3& p, double cell_size);
  static Key key_of(std::int64_t x, std::int64_t y, std::int64_t z);
  static Key key_of(const Cell& c) { return key_of(c[0], c[1], c[2]); }
  // Whether a query from a point of cell `from` meets the points of the cell with key `key`: three key
  // ranges, one per x column, from (x, y - 1, z - 1) to (x, y + 1, z + 1). A query's result is the points
  // of those cells within the radius, in (key, id) order: the order a caller without the grid reproduces.
  static bool visits(const Cell& from, Key key);

 private:
  std::span<const Vec3> points_;
  double cell_size_ = 1.0;
  std::vector<std::pair<Key, std::size_t>> entries_;  // sorted by (key, id)
  // The last queried cell and the entry ranges [first, second) of its 3 x columns.
  mutable bool cached_ = false;
  mutable Cell cached_cell_{};
  mutable std::array<std::pair<std::size_t, std::size_t>, 3> columns_{};
};

}  // namespace ef::avoidance
