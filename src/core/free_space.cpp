// The free part of the domain as walls; see free_space.hpp.
#include "core/free_space.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ef {

namespace {
constexpr double kTolerance = 1e-9;  // m
}  // namespace

FreeSpace::FreeSpace(const Grid& grid, const std::vector<Box>& obstacles, double clearance)
    : dims_(grid.dims()),
      grid_(grid),
      any_blocked_(grid.free_count() < grid.size()),
      obstacles_(obstacles),
      clearance_(std::max(0.0, clearance)) {
  for (int d = 0; d < dims_; ++d) clearance_ = std::min(clearance_, 0.4 * grid.cell_size(d));
  const auto& n = grid.cells();
  const auto& lo = grid.lo();
  const auto& hi = grid.hi();
  // 1. The faces between a blocked and a free cell, merged along `merge` (the first other used axis).
  for (int d = 0; d < dims_; ++d) {
    const int merge = dims_ == 1 ? -1 : (d == 0 ? 1 : 0);
    const int third = 3 - d - (merge < 0 ? 0 : merge);  // the remaining axis (only used in 3-D)
    const int n_merge = merge < 0 ? 1 : n[static_cast<std::size_t>(merge)];
    const int n_third = dims_ == 3 ? n[static_cast<std::size_t>(third)] : 1;
    for (int b = 1; b < n[static_cast<std::size_t>(d)]; ++b) {
      for (int t = 0; t < n_third; ++t) {
        int run_start = -1;
        for (int m = 0; m <= n_merge; ++m) {
          bool exposed = false;
          if (m < n_merge) {
            std::array<int, 3> upper{0, 0, 0};
            upper[static_cast<std::size_t>(d)] = b;
            if (merge >= 0) upper[static_cast<std::size_t>(merge)] = m;
            if (dims_ == 3) upper[static_cast<std::size_t>(third)] = t;
            std::array<int, 3> lower = upper;
            lower[static_cast<std::size_t>(d)] = b - 1;
            exposed = grid.blocked(grid.index(upper[0], upper[1], upper[2])) !=
                      grid.blocked(grid.index(lower[0], lower[1], lower[2]));
          }
          if (exposed && run_start < 0) run_start = m;
          if (!exposed && run_start >= 0) {
            Face f;
            f.axis = d;
            f.lo = Vec3::Zero();
            f.hi = Vec3::Zero();
            f.lo[d] = f.hi[d] = lo[static_cast<std::size_t>(d)] + b * grid.cell_size(d);
            if (merge >= 0) {
              f.lo[merge] = lo[static_cast<std::size_t>(merge)] + run_start * grid.cell_size(merge);
              f.hi[merge] = lo[static_cast<std::size_t>(merge)] + m * grid.cell_size(merge);
            }
            if (dims_ == 3) {
              f.lo[third] = lo[static_cast<std::size_t>(third)] + t * grid.cell_size(third);
              f.hi[third] = lo[static_cast<std::size_t>(third)] + (t + 1) * grid.cell_size(third);
            }
            faces_.push_back(f);
            run_start = -1;
          }
        }
      }
    }
  }
  // 2. The faces of every obstacle box, clipped to the domain.
  for (const Box& box : obstacles_) {
    Box clipped = box;
    bool inside = true;
    for (int d = 0; d < dims_; ++d) {
      clipped.min[d] = std::max(box.min[d], lo[static_cast<std::size_t>(d)]);
      clipped.max[d] = std::min(box.max[d], hi[static_cast<std::size_t>(d)]);
      inside = inside && clipped.min[d] <= clipped.max[d];
    }
    if (!inside) continue;
    for (int d = 0; d < dims_; ++d)
      for (const double x : {clipped.min[d], clipped.max[d]}) {
        Face f;
        f.axis = d;
        f.lo = Vec3::Zero();
        f.hi = Vec3::Zero();
        for (int e = 0; e < dims_; ++e) {
          f.lo[e] = clipped.min[e];
          f.hi[e] = clipped.max[e];
        }
        f.lo[d] = f.hi[d] = x;
        faces_.push_back(f);
      }
  }
  // 3. The buckets.
  double largest_cell = 0.0;
  for (int d = 0; d < dims_; ++d) largest_cell = std::max(largest_cell, grid.cell_size(d));
  bucket_ = std::max(1.0, 4.0 * largest_cell);
  std::size_t total = 1;
  for (int d = 0; d < dims_; ++d) {
    const double extent = hi[static_cast<std::size_t>(d)] - lo[static_cast<std::size_t>(d)];
    buckets_[static_cast<std::size_t>(d)] = std::max(1, static_cast<int>(std::ceil(extent / bucket_)));
    total *= static_cast<std::size_t>(buckets_[static_cast<std::size_t>(d)]);
  }
  by_bucket_.assign(total, {});
  const auto bucket_range = [&](double a, double b, int d) {
    const double origin = lo[static_cast<std::size_t>(d)];
    const int last = buckets_[static_cast<std::size_t>(d)] - 1;
    const int from = std::clamp(static_cast<int>(std::floor((a - origin) / bucket_)), 0, last);
    const int to = std::clamp(static_cast<int>(std::floor((b - origin) / bucket_)), 0, last);
    return std::pair<int, int>(from, to);
  };
  for (std::size_t id = 0; id < faces_.size(); ++id) {
    std::array<std::pair<int, int>, 3> r{{{0, 0}, {0, 0}, {0, 0}}};
    for (int d = 0; d < dims_; ++d) r[static_cast<std::size_t>(d)] = bucket_range(faces_[id].lo[d], faces_[id].hi[d], d);
    for (int k = r[2].first; k <= r[2].second; ++k)
      for (int j = r[1].first; j <= r[1].second; ++j)
        for (int i = r[0].first; i <= r[0].second; ++i)
          by_bucket_[static_cast<std::size_t>(i + buckets_[0] * (j + buckets_[1] * k))].push_back(id);
  }
}

Vec3 FreeSpace::nearest_on(const Face& f, const Vec3& p) const {
  Vec3 q = p;
  for (int d = 0; d < dims_; ++d) q[d] = std::clamp(p[d], f.lo[d], f.hi[d]);
  return q;
}

void FreeSpace::candidates(const Vec3& p, double reach, std::vector<std::size_t>& ids) const {
  ids.clear();
  std::array<std::pair<int, int>, 3> r{{{0, 0}, {0, 0}, {0, 0}}};
  for (int d = 0; d < dims_; ++d) {
    const double origin = grid_.lo()[static_cast<std::size_t>(d)];
    const int last = buckets_[static_cast<std::size_t>(d)] - 1;
    const double a = (p[d] - reach - origin) / bucket_, b = (p[d] + reach - origin) / bucket_;
    if (!(b >= 0.0) || !(a <= static_cast<double>(last) + 1.0)) return;  // entirely outside (or NaN)
    r[static_cast<std::size_t>(d)] = {std::clamp(static_cast<int>(std::floor(a)), 0, last),
                                      std::clamp(static_cast<int>(std::floor(b)), 0, last)};
  }
  for (int k = r[2].first; k <= r[2].second; ++k)
    for (int j = r[1].first; j <= r[1].second; ++j)
      for (int i = r[0].first; i <= r[0].second; ++i) {
        const auto& bucket = by_bucket_[static_cast<std::size_t>(i + buckets_[0] * (j + buckets_[1] * k))];
        ids.insert(ids.end(), bucket.begin(), bucket.end());
      }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
}

bool FreeSpace::in_solid(const Vec3& p) const {
  if (!bounded()) return false;
  for (const Box& b : obstacles_)
    if (b.contains(p, dims_)) return true;
  if (!any_blocked_) return false;  // what the cell lookup below would find for every point
  Vec3 q = Vec3::Zero();
  for (int d = 0; d < dims_; ++d) q[d] = p[d];
  const auto c = grid_.cell_of(q);
  return c && grid_.blocked(grid_.index((*c)[0], (*c)[1], (*c)[2]));
}

void FreeSpace::walls_near(const Vec3& p, double reach, std::vector<Wall>& out, std::size_t max_walls) const {
  out.clear();
  if (!bounded()) return;
  for (int d = 0; d < dims_; ++d) {
    const double below = p[d] - grid_.lo()[static_cast<std::size_t>(d)];
    const double above = grid_.hi()[static_cast<std::size_t>(d)] - p[d];
    Vec3 n = Vec3::Zero();
    n[d] = 1.0;
    if (below <= reach) out.push_back({n, below});
    if (above <= reach) out.push_back({-n, above});
  }
  const bool inside = in_solid(p);
  thread_local std::vector<std::size_t> ids;
  // Inside a solid the way out may be farther than `reach`: look as far as the solid's faces can be.
  candidates(p, inside ? std::max(reach, 2.0 * bucket_) : reach, ids);
  Wall nearest_inside{Vec3::Zero(), -std::numeric_limits<double>::infinity()};
  bool have_inside = false;
  for (const std::size_t id : ids) {
    const Face& f = faces_[id];
    const Vec3 q = nearest_on(f, p);
    Vec3 v = Vec3::Zero();
    for (int d = 0; d < dims_; ++d) v[d] = p[d] - q[d];
    const double dist = v.norm();
    Vec3 normal;
    if (dist > 1e-12) {
      normal = inside ? Vec3(-v / dist) : Vec3(v / dist);
    } else {
      // On the face itself: towards its free side.
      normal = Vec3::Zero();
      Vec3 probe = p;
      probe[f.axis] += 1e-6;
      normal[f.axis] = in_solid(probe) ? -1.0 : 1.0;
    }
    if (inside) {
      // Only the nearest face leads out.
      if (!have_inside || -dist > nearest_inside.distance) nearest_inside = {normal, -dist};
      have_inside = true;
    } else if (dist <= reach) {
      out.push_back({normal, dist});
    }
  }
  if (have_inside) out.push_back(nearest_inside);
  std::stable_sort(out.begin(), out.end(), [](const Wall& a, const Wall& b) { return a.distance < b.distance; });
  if (out.size() > max_walls) out.resize(max_walls);
}

double FreeSpace::wall_distance(const Vec3& p, double reach) const {
  thread_local std::vector<Wall> walls;
  walls_near(p, reach, walls, std::numeric_limits<std::size_t>::max());
  return walls.empty() ? reach : std::min(reach, walls.front().distance);
}

bool FreeSpace::clear(const Vec3& p) const {
  if (!bounded()) return true;
  return !in_solid(p) && wall_distance(p, clearance_ + 1.0) >= clearance_ - kTolerance;
}

bool FreeSpace::segment_clear(const Vec3& a, const Vec3& b) const {
  if (!bounded()) return true;
  double smallest_cell = std::numeric_limits<double>::infinity();
  for (int d = 0; d < dims_; ++d) smallest_cell = std::min(smallest_cell, grid_.cell_size(d));
  const double step = clearance_ > 0.0 ? std::min(clearance_, 0.1 * smallest_cell) : 0.1 * smallest_cell;
  const double needed = clearance_ + 0.5 * step;
  Vec3 d = Vec3::Zero();
  for (int k = 0; k < dims_; ++k) d[k] = b[k] - a[k];
  const int samples = std::max(1, static_cast<int>(std::ceil(d.norm() / step)));
  for (int k = 0; k <= samples; ++k) {
    const Vec3 p = a + d * (static_cast<double>(k) / samples);
    if (in_solid(p) || wall_distance(p, needed + kTolerance) < needed - kTolerance) return false;
  }
  return true;
}

Vec3 FreeSpace::clamp(const Vec3& p) const {
  if (!bounded()) return p;
  const double c = clearance_;
  const auto keep_in_domain = [&](Vec3& q) {
    for (int d = 0; d < dims_; ++d) {
      const double a = grid_.lo()[static_cast<std::size_t>(d)] + c, b = grid_.hi()[static_cast<std::size_t>(d)] - c;
      q[d] = a <= b ? std::clamp(q[d], a, b) : 0.5 * (a + b);
    }
  };
  Vec3 q = p;
  keep_in_domain(q);
  std::vector<Wall> walls;
  for (int iteration = 0; iteration < 16; ++iteration) {
    walls_near(q, c + 1.0, walls, std::numeric_limits<std::size_t>::max());
    // Settled only outside the solids: a push through a face that another solid covers (a box in a blocked
    // cell, two boxes that overlap) lands on that face, within the tolerance of it when c = 0.
    const bool solid = in_solid(q);
    if (!solid && (walls.empty() || walls.front().distance >= c - kTolerance)) return q;
    if (walls.empty()) break;
    const Wall& worst = walls.front();
    q += (c - worst.distance + 2.0 * kTolerance) * worst.normal;
    keep_in_domain(q);
  }
  if (clear(q)) return q;
  // A pocket that pushing does not leave: the nearest clear free cell centre, ring by ring.
  Vec3 home = Vec3::Zero();
  for (int d = 0; d < dims_; ++d) home[d] = p[d];
  keep_in_domain(home);
  const auto start = grid_.cell_of(home);
  if (!start) return q;
  const auto& n = grid_.cells();
  double smallest_cell = std::numeric_limits<double>::infinity();
  int widest = 0;
  for (int d = 0; d < dims_; ++d) {
    smallest_cell = std::min(smallest_cell, grid_.cell_size(d));
    widest = std::max(widest, n[static_cast<std::size_t>(d)]);
  }
  double best = std::numeric_limits<double>::infinity();
  Vec3 found = q;
  for (int ring = 0; ring <= widest; ++ring) {
    if ((ring - 1) * smallest_cell > std::sqrt(best)) break;
    const int rk = dims_ == 3 ? ring : 0, rj = dims_ >= 2 ? ring : 0;
    for (int k = -rk; k <= rk; ++k)
      for (int j = -rj; j <= rj; ++j)
        for (int i = -ring; i <= ring; ++i) {
          if (std::max({std::abs(i), std::abs(j), std::abs(k)}) != ring) continue;
          const int ci = (*start)[0] + i, cj = (*start)[1] + j, ck = (*start)[2] + k;
          if (ci < 0 || cj < 0 || ck < 0 || ci >= n[0] || cj >= n[1] || ck >= n[2]) continue;
          const std::size_t index = grid_.index(ci, cj, ck);
          if (grid_.blocked(index)) continue;
          Vec3 centre = p;
          const Vec3 cc = grid_.centre(index);
          for (int d = 0; d < dims_; ++d) centre[d] = cc[d];
          const double d2 = (centre - p).squaredNorm();
          if (d2 < best && clear(centre)) {
            best = d2;
            found = centre;
          }
        }
  }
  return found;
}

}  // namespace ef
