// Geodesic distance on a 2-D grid (scenario.md, "Geodesic distance"): the M nearest sources of every
// cell by shortest path around the blocked squares, with the gradient of each distance. Method: docs/coverage.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "core/grid.hpp"
#include "core/vec.hpp"

namespace ef::coverage {

// One of a cell's nearest sources. A slot no source reaches has source -1 and distance +infinity.
struct GeodesicLabel {
  double distance = std::numeric_limits<double>::infinity();
  std::int32_t source = -1;
  // The first point after the source on the path (internal point id; -1: the cell centre itself).
  std::int32_t first_hop = -1;
};

// The M nearest sources of every cell by geodesic distance to its centre, ties by source index.
class GeodesicLabels {
 public:
  int per_cell() const { return per_cell_; }
  std::size_t cells() const { return per_cell_ ? labels_.size() / static_cast<std::size_t>(per_cell_) : 0; }
  // The cell's labels, nearest first; blocked and unreachable cells have none (all slots empty).
  std::span<const GeodesicLabel> at(std::size_t cell) const {
    return {labels_.data() + cell * static_cast<std::size_t>(per_cell_), static_cast<std::size_t>(per_cell_)};
  }
  // The first point q after the source on the label's shortest path: the first obstacle corner it
  // bends at, or the cell centre when the source sees it.
  Vec3 first_point(std::size_t cell, const GeodesicLabel& label) const;
  // d distance / d p_source = (p - q) / |p - q| (zero when p = q or for an empty slot).
  Vec3 gradient(std::size_t cell, const GeodesicLabel& label) const;
  std::size_t bytes() const { return labels_.capacity() * sizeof(GeodesicLabel); }

 private:
  friend class GeodesicWorkspace;
  int per_cell_ = 0;
  int nx_ = 0, ny_ = 0;
  double lo_x_ = 0, lo_y_ = 0, hx_ = 1, hy_ = 1;
  std::vector<Vec3> sources_;
  std::vector<GeodesicLabel> labels_;
};

// The propagation's working memory and what it derives from the grid alone (the clearance map, the
// convex corners), kept from one call to the next while the grid stays the same: the coverage kernel
// evaluates many positions on one grid, and on a large one allocating (and zeroing) the slots anew
// took as long as the propagation itself. One thread at a time.
class GeodesicWorkspace {
 public:
  GeodesicWorkspace();
  ~GeodesicWorkspace();
  GeodesicWorkspace(GeodesicWorkspace&&) noexcept;
  GeodesicWorkspace& operator=(GeodesicWorkspace&&) noexcept;
  // As geodesic_nearest below; the result lives in the workspace until its next call.
  const GeodesicLabels& nearest(const Grid& grid, const std::vector<Vec3>& sources, int per_cell);
  std::size_t bytes() const;

 private:
  friend GeodesicLabels geodesic_nearest(const Grid& grid, const std::vector<Vec3>& sources, int per_cell);
  void fill(const Grid& grid, const std::vector<Vec3>& sources, int per_cell, GeodesicLabels& out);
  struct State;
  std::unique_ptr<State> state_;
};

// Distance from one source to every cell centre and its gradient w.r.t. the source (+infinity and
// zero where unreachable or blocked).
struct GeodesicField {
  std::vector<double> distance;
  std::vector<Vec3> gradient;
};

// The M = `per_cell` nearest of `sources` for every cell, in one propagation (no per-source fields).
// Sources lie in the domain and not inside a blocked cell (on its boundary is fine). Throws
// std::invalid_argument for a grid that is not 2-D, per_cell < 1, or a source outside the free space.
GeodesicLabels geodesic_nearest(const Grid& grid, const std::vector<Vec3>& sources, int per_cell);
GeodesicField geodesic_field(const Grid& grid, const Vec3& source);

}  // namespace ef::coverage
