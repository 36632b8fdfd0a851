// Grid geometry: the normative cell-centre rule and blocked cells.
#include "core/grid.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace ef {

Grid::Grid(int dims, std::array<double, 3> lo, std::array<double, 3> hi, std::array<int, 3> cells)
    : dims_(dims), lo_(lo), hi_(hi), cells_(cells) {
  assert(dims >= 1 && dims <= 3);
  std::size_t total = 1;
  for (int d = 0; d < 3; ++d) {
    if (d >= dims_) {
      lo_[d] = hi_[d] = 0.0;
      cells_[d] = 1;
    }
    assert(cells_[d] >= 1);
    size_[d] = (hi_[d] - lo_[d]) / cells_[d];
    total *= static_cast<std::size_t>(cells_[d]);
  }
  blocked_.assign(total, 0);
}

double Grid::cell_volume() const {
  double v = 1.0;
  for (int d = 0; d < dims_; ++d) v *= size_[d];
  return v;
}

std::array<int, 3> Grid::coords(std::size_t index) const {
  const auto nx = static_cast<std::size_t>(cells_[0]);
  const auto ny = static_cast<std::size_t>(cells_[1]);
  return {static_cast<int>(index % nx), static_cast<int>((index / nx) % ny), static_cast<int>(index / (nx * ny))};
}

Vec3 Grid::centre(std::array<int, 3> c) const {
  Vec3 p = Vec3::Zero();
  for (int d = 0; d < dims_; ++d) p[d] = centre_coord(d, c[d]);
  return p;
}

Vec3 Grid::centre(std::size_t index) const { return centre(coords(index)); }

bool Grid::contains(const Vec3& p) const {
  for (int d = 0; d < dims_; ++d)
    if (!(p[d] >= lo_[d] && p[d] <= hi_[d])) return false;
  return true;
}

std::optional<std::array<int, 3>> Grid::cell_of(const Vec3& p) const {
  if (!contains(p)) return std::nullopt;
  std::array<int, 3> c{0, 0, 0};
  for (int d = 0; d < dims_; ++d) {
    int j = static_cast<int>(std::floor((p[d] - lo_[d]) / size_[d]));
    c[d] = std::clamp(j, 0, cells_[d] - 1);
  }
  return c;
}

void Grid::block_box(const Box& box) {
  for (std::size_t idx = 0; idx < blocked_.size(); ++idx)
    if (box.contains(centre(idx), dims_)) blocked_[idx] = 1;
}

std::size_t Grid::free_count() const {
  return static_cast<std::size_t>(std::count(blocked_.begin(), blocked_.end(), std::uint8_t{0}));
}

}  // namespace ef
