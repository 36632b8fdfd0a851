// The exact geodesic distance by brute force for the tests (Dijkstra on the visibility graph of every
// blocked square's corners, segment tests by clipping), written independently of the module's method,
// and the random maps the tests draw.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <vector>

#include "core/grid.hpp"
#include "core/rng.hpp"
#include "core/vec.hpp"

namespace ef::coverage::geodesic_testing {
inline constexpr double kInf = std::numeric_limits<double>::infinity();



struct Pt {
  double u, v;  // cell units: cell (i, j) is [i, i+1] x [j, j+1]
};

// Exact sight between two points in cell units on a grid's blocked squares (no precomputation): the
// part of the reference that large maps can afford.
class Sight {
 public:
  explicit Sight(const Grid& grid)
      : g_(grid), nx_(grid.cells()[0]), ny_(grid.cells()[1]), hx_(grid.cell_size(0)), hy_(grid.cell_size(1)) {}

  Pt to_cells(const Vec3& p) const { return {(p.x() - g_.lo()[0]) / hx_, (p.y() - g_.lo()[1]) / hy_}; }
  Pt centre(std::size_t c) const {
    return {static_cast<double>(c % static_cast<std::size_t>(nx_)) + 0.5, static_cast<double>(c / static_cast<std::size_t>(nx_)) + 0.5};
  }
  double metric(Pt a, Pt b) const { return std::hypot((a.u - b.u) * hx_, (a.v - b.v) * hy_); }

  // Whether the straight segment a-b is a feasible path: it enters no blocked square's interior, runs
  // along no side that two blocked squares share, and passes no vertex at which two blocked squares
  // touch diagonally. Outside the grid counts as blocked (the boundary is a wall).
  bool sight(Pt a, Pt b) const {
    const double du = b.u - a.u, dv = b.v - a.v;
    const int i0 = static_cast<int>(std::floor(std::min(a.u, b.u))) - 1, i1 = static_cast<int>(std::floor(std::max(a.u, b.u))) + 1;
    const int j0 = static_cast<int>(std::floor(std::min(a.v, b.v))) - 1, j1 = static_cast<int>(std::floor(std::max(a.v, b.v))) + 1;
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i)
        if (blocked(i, j) && enters_open_square(a, du, dv, i, j)) return false;
    const double eps = 1e-12;
    if (du == 0.0 && a.u == std::floor(a.u)) {  // along a vertical grid line
      const int k = static_cast<int>(a.u);
      for (int j = j0; j <= j1; ++j) {
        const double overlap = std::min<double>(j + 1, std::max(a.v, b.v)) - std::max<double>(j, std::min(a.v, b.v));
        if (overlap > eps && blocked(k - 1, j) && blocked(k, j)) return false;
      }
    }
    if (dv == 0.0 && a.v == std::floor(a.v)) {
      const int l = static_cast<int>(a.v);
      for (int i = i0; i <= i1; ++i) {
        const double overlap = std::min<double>(i + 1, std::max(a.u, b.u)) - std::max<double>(i, std::min(a.u, b.u));
        if (overlap > eps && blocked(i, l - 1) && blocked(i, l)) return false;
      }
    }
    // Vertices strictly inside the segment.
    for (int k = i0; k <= i1 + 1; ++k)
      for (int l = j0; l <= j1 + 1; ++l) {
        const double cross = (k - a.u) * dv - (l - a.v) * du;
        if (std::abs(cross) > 1e-9 * (std::abs(du) + std::abs(dv))) continue;
        const double t = ((k - a.u) * du + (l - a.v) * dv) / (du * du + dv * dv);
        if (t <= eps || t >= 1.0 - eps) continue;
        if (pinch(k, l)) return false;
      }
    return true;
  }

  // Vertex (k, l) is a corner at which two blocked squares touch diagonally.
  bool pinch(int k, int l) const {
    return (blocked(k - 1, l - 1) && blocked(k, l)) || (blocked(k, l - 1) && blocked(k - 1, l));
  }
  bool blocked(int i, int j) const {
    return i < 0 || j < 0 || i >= nx_ || j >= ny_ || g_.blocked(g_.index(i, j));
  }

 protected:
  // Liang-Barsky clip of a + t(du, dv), t in [0, 1], to the closed square; a clipped piece of positive
  // length whose midpoint is strictly inside means the segment crosses the open square (a chord of a
  // convex set lies on one side or crosses the interior).
  static bool enters_open_square(Pt a, double du, double dv, int i, int j) {
    double t0 = 0.0, t1 = 1.0;
    auto clip = [&](double p, double q) {
      if (p == 0.0) return q >= 0.0;
      const double t = q / p;
      if (p < 0.0) t0 = std::max(t0, t);
      else t1 = std::min(t1, t);
      return t0 <= t1;
    };
    if (!clip(-du, a.u - i) || !clip(du, i + 1 - a.u) || !clip(-dv, a.v - j) || !clip(dv, j + 1 - a.v)) return false;
    if (t1 - t0 <= 1e-12) return false;
    const double tm = 0.5 * (t0 + t1), mu = a.u + tm * du, mv = a.v + tm * dv, e = 1e-12;
    return mu > i + e && mu < i + 1 - e && mv > j + e && mv < j + 1 - e;
  }

  const Grid& g_;
  int nx_, ny_;
  double hx_, hy_;
};

// The exact geodesic distance by brute force, independent of the module's method.
class Reference : public Sight {
 public:
  explicit Reference(const Grid& grid) : Sight(grid) {
    // Nodes: every corner of every blocked square (convex or not; the sight test sorts them out), except
    // where two blocked squares touch only at that corner: a path may not pass there.
    std::vector<char> seen(static_cast<std::size_t>((nx_ + 1) * (ny_ + 1)), 0);
    for (int j = 0; j < ny_; ++j)
      for (int i = 0; i < nx_; ++i)
        if (blocked(i, j))
          for (int l = j; l <= j + 1; ++l)
            for (int k = i; k <= i + 1; ++k)
              if (!seen[static_cast<std::size_t>(k + (nx_ + 1) * l)] && !pinch(k, l)) {
                seen[static_cast<std::size_t>(k + (nx_ + 1) * l)] = 1;
                corners_.push_back({static_cast<double>(k), static_cast<double>(l)});
              }
    const std::size_t nc = corners_.size();
    corner_sight_.assign(nc * nc, 0);
    for (std::size_t a = 0; a < nc; ++a)
      for (std::size_t b = a + 1; b < nc; ++b)
        corner_sight_[a * nc + b] = corner_sight_[b * nc + a] = sight(corners_[a], corners_[b]);
    cell_sight_.assign(grid.size() * nc, 0);
    for (std::size_t c = 0; c < grid.size(); ++c)
      if (!grid.blocked(c))
        for (std::size_t a = 0; a < nc; ++a) cell_sight_[c * nc + a] = sight(centre(c), corners_[a]);
  }

  // Distance from p to every cell centre (+inf on blocked and unreachable cells).
  std::vector<double> field(const Vec3& source) const {
    const Pt p = to_cells(source);
    const std::size_t nc = corners_.size();
    std::vector<double> dist(nc, kInf);
    std::vector<char> done(nc, 0);
    using Item = std::pair<double, std::size_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
    for (std::size_t a = 0; a < nc; ++a)
      if (sight(p, corners_[a])) {
        dist[a] = metric(p, corners_[a]);
        heap.push({dist[a], a});
      }
    while (!heap.empty()) {
      const auto [d, a] = heap.top();
      heap.pop();
      if (done[a]) continue;
      done[a] = 1;
      for (std::size_t b = 0; b < nc; ++b)
        if (!done[b] && corner_sight_[a * nc + b]) {
          const double db = d + metric(corners_[a], corners_[b]);
          if (db < dist[b]) {
            dist[b] = db;
            heap.push({db, b});
          }
        }
    }
    std::vector<double> out(g_.size(), kInf);
    for (std::size_t c = 0; c < g_.size(); ++c) {
      if (g_.blocked(c)) continue;
      if (sight(p, centre(c))) out[c] = metric(p, centre(c));
      for (std::size_t a = 0; a < nc; ++a)
        if (cell_sight_[c * nc + a]) out[c] = std::min(out[c], dist[a] + metric(corners_[a], centre(c)));
    }
    return out;
  }

 private:
  std::vector<Pt> corners_;
  std::vector<char> corner_sight_, cell_sight_;
};

inline Grid random_map(Rng& rng, bool square_cells) {
  const int nx = 12 + static_cast<int>(rng.below(19)), ny = square_cells ? nx : 12 + static_cast<int>(rng.below(19));
  const double width = rng.uniform(2.0, 6.0);
  const double height = square_cells ? width * ny / nx : rng.uniform(2.0, 6.0);
  Grid grid(2, {0, 0, 0}, {width, height, 0}, {nx, ny, 1});
  auto block = [&](int i, int j) {
    if (i >= 0 && j >= 0 && i < nx && j < ny) grid.set_blocked(grid.index(i, j), true);
  };
  const int boxes = static_cast<int>(rng.below(5));
  for (int b = 0; b < boxes; ++b) {
    const int i = static_cast<int>(rng.below(static_cast<std::uint64_t>(nx))), j = static_cast<int>(rng.below(static_cast<std::uint64_t>(ny)));
    const int w = 1 + static_cast<int>(rng.below(6)), h = 1 + static_cast<int>(rng.below(6));
    for (int y = j; y < j + h; ++y)
      for (int x = i; x < i + w; ++x) block(x, y);
  }
  const int singles = static_cast<int>(rng.below(static_cast<std::uint64_t>(nx * ny / 12 + 1)));
  for (int s = 0; s < singles; ++s)
    block(static_cast<int>(rng.below(static_cast<std::uint64_t>(nx))), static_cast<int>(rng.below(static_cast<std::uint64_t>(ny))));
  const int pairs = static_cast<int>(rng.below(6));  // squares touching only at a corner
  for (int s = 0; s < pairs; ++s) {
    const int i = static_cast<int>(rng.below(static_cast<std::uint64_t>(nx))), j = static_cast<int>(rng.below(static_cast<std::uint64_t>(ny)));
    block(i, j);
    rng.below(2) ? block(i + 1, j + 1) : block(i + 1, j - 1);
  }
  return grid;
}

// A uniformly drawn point in a free cell (inside the cell, so never on a blocked square).
inline Vec3 random_free_point(const Grid& grid, Rng& rng) {
  for (;;) {
    const Vec3 p(rng.uniform(grid.lo()[0], grid.hi()[0]), rng.uniform(grid.lo()[1], grid.hi()[1]), 0.0);
    const auto c = grid.cell_of(p);
    if (c && !grid.blocked(grid.index((*c)[0], (*c)[1]))) return p;
  }
}

inline Grid open_grid(int nx, int ny, double width, double height) { return Grid(2, {0, 0, 0}, {width, height, 0}, {nx, ny, 1}); }

}  // namespace ef::coverage::geodesic_testing
