// Entry in order (entry_order.hpp; docs/liveness.md).
#include "group/dispatch/entry_order.hpp"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <deque>
#include <limits>
#include <numbers>

namespace ef::dispatch {

namespace {

constexpr int kNeighbours[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {1, -1}, {-1, 1}, {-1, -1}};

}  // namespace

bool EntryMap::step_open(int ix, int iy, const int (&d)[2], std::uint32_t parked) const {
  // A diagonal step only where both cells beside it are open: no corner is cut.
  if (d[0] != 0 && d[1] != 0 && (!open(ix + d[0], iy, parked) || !open(ix, iy + d[1], parked))) return false;
  return open(ix + d[0], iy + d[1], parked);
}

EntryMap::EntryMap(const FreeSpace& space, const Vec3& centre, const std::vector<Vec3>& slots, double margin,
                   EntryConfig config, const std::vector<Vec3>& others)
    : space_(&space), config_(config), slots_(slots) {
  assert(config_.cell > 0.0 && slots_.size() <= 32);
  double extent = 0.0;
  for (const Vec3& s : slots_) extent = std::max(extent, (s - centre).head<2>().norm());
  const double half = extent + margin;
  const int n = 2 * static_cast<int>(std::ceil(half / config_.cell)) + 1;
  nx_ = ny_ = n;
  origin_ = centre;
  origin_.x() -= config_.cell * (n / 2);
  origin_.y() -= config_.cell * (n / 2);
  if (!slots_.empty()) origin_.z() = slots_.front().z();
  const auto cells = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  clear_.assign(cells, 0);
  near_.assign(cells, 0);
  goal_.assign(cells, 0);
  for (int iy = 0; iy < ny_; ++iy)
    for (int ix = 0; ix < nx_; ++ix) {
      const Vec3 p = point(ix, iy);
      const auto c = static_cast<std::size_t>(index(ix, iy));
      bool clear = space.clear(p);
      for (const Vec3& q : others) clear = clear && (p - q).head<2>().norm() >= config_.safety;
      clear_[c] = clear ? 1 : 0;
      for (std::size_t k = 0; k < slots_.size(); ++k) {
        const double d = (p - slots_[k]).head<2>().norm();
        if (d < config_.safety) near_[c] |= 1u << k;
        if (d <= config_.reach) goal_[c] |= 1u << k;
      }
    }
}

Vec3 EntryMap::point(int ix, int iy) const {
  return Vec3(origin_.x() + config_.cell * ix, origin_.y() + config_.cell * iy, origin_.z());
}

bool EntryMap::open(int ix, int iy, std::uint32_t parked) const {
  if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) return false;
  const auto c = static_cast<std::size_t>(index(ix, iy));
  return clear_[c] != 0 && (near_[c] & parked) == 0;
}

bool EntryMap::reachable(int j, std::uint32_t parked) const {
  assert(j >= 0 && j < slot_count() && (parked & (1u << j)) == 0);
  std::vector<std::uint8_t> seen(clear_.size(), 0);
  std::deque<int> queue;
  auto push = [&](int ix, int iy) {
    if (!open(ix, iy, parked)) return false;
    const int c = index(ix, iy);
    if (seen[static_cast<std::size_t>(c)]) return false;
    seen[static_cast<std::size_t>(c)] = 1;
    queue.push_back(c);
    return (goal_[static_cast<std::size_t>(c)] & (1u << j)) != 0;
  };
  for (int i = 0; i < nx_; ++i) {
    if (push(i, 0) || push(i, ny_ - 1)) return true;
  }
  for (int i = 0; i < ny_; ++i) {
    if (push(0, i) || push(nx_ - 1, i)) return true;
  }
  while (!queue.empty()) {
    const int c = queue.front();
    queue.pop_front();
    const int ix = c % nx_, iy = c / nx_;
    for (const auto& d : kNeighbours)
      if (step_open(ix, iy, d, parked) && push(ix + d[0], iy + d[1])) return true;
  }
  return false;
}

std::vector<int> EntryMap::distances_from(int j, std::uint32_t parked) const {
  std::vector<int> dist(clear_.size(), -1);
  std::deque<int> queue;
  for (int iy = 0; iy < ny_; ++iy)
    for (int ix = 0; ix < nx_; ++ix) {
      const int c = index(ix, iy);
      if ((goal_[static_cast<std::size_t>(c)] & (1u << j)) && open(ix, iy, parked)) {
        dist[static_cast<std::size_t>(c)] = 0;
        queue.push_back(c);
      }
    }
  while (!queue.empty()) {
    const int c = queue.front();
    queue.pop_front();
    const int ix = c % nx_, iy = c / nx_;
    for (const auto& d : kNeighbours) {
      if (!step_open(ix, iy, d, parked)) continue;
      const auto n = static_cast<std::size_t>(index(ix + d[0], iy + d[1]));
      if (dist[n] >= 0) continue;
      dist[n] = dist[static_cast<std::size_t>(c)] + 1;
      queue.push_back(static_cast<int>(n));
    }
  }
  return dist;
}

bool EntryMap::leg_open(const Vec3& a, const Vec3& b, std::uint32_t parked) const {
  const double length = (b - a).head<2>().norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(length / (0.5 * config_.cell))));
  for (int s = 0; s <= steps; ++s) {
    const Vec3 p = a + (b - a) * (static_cast<double>(s) / steps);
    const int ix = static_cast<int>(std::lround((p.x() - origin_.x()) / config_.cell));
    const int iy = static_cast<int>(std::lround((p.y() - origin_.y()) / config_.cell));
    if (!open(ix, iy, parked)) return false;
  }
  return true;
}

std::vector<Vec3> EntryMap::route(const Vec3& from, int j, std::uint32_t parked) const {
  const Vec3 slot = slots_[static_cast<std::size_t>(j)];
  const auto dist = distances_from(j, parked);
  const int fx = static_cast<int>(std::lround((from.x() - origin_.x()) / config_.cell));
  const int fy = static_cast<int>(std::lround((from.y() - origin_.y()) / config_.cell));
  // The start: the reached cell nearest `from` within a safety distance of it (a UAV pressed against a
  // parked neighbour sits in a closed cell).
  const int r = static_cast<int>(std::ceil(config_.safety / config_.cell));
  int start = -1;
  double best = std::numeric_limits<double>::infinity();
  for (int y = fy - r; y <= fy + r; ++y)
    for (int x = fx - r; x <= fx + r; ++x) {
      if (x < 0 || y < 0 || x >= nx_ || y >= ny_) continue;
      const int c = index(x, y);
      if (dist[static_cast<std::size_t>(c)] < 0) continue;
      const double d = std::hypot(static_cast<double>(x - fx), static_cast<double>(y - fy));
      if (d < best) {
        best = d;
        start = c;
      }
    }
  if (start < 0) return {slot};
  // Down the distances to the slot, then the corners where the straight legs must turn.
  std::vector<Vec3> cells{point(start % nx_, start / nx_)};
  int c = start;
  while (dist[static_cast<std::size_t>(c)] > 0) {
    const int ix = c % nx_, iy = c / nx_;
    int next = -1;
    for (const auto& d : kNeighbours) {
      if (!step_open(ix, iy, d, parked)) continue;
      const int n = index(ix + d[0], iy + d[1]);
      if (dist[static_cast<std::size_t>(n)] == dist[static_cast<std::size_t>(c)] - 1) {
        next = n;
        break;
      }
    }
    assert(next >= 0);
    c = next;
    cells.push_back(point(c % nx_, c / nx_));
  }
  std::vector<Vec3> out;
  Vec3 anchor = from;
  std::size_t k = 0;
  while (k + 1 < cells.size()) {
    std::size_t far = k + 1;
    while (far + 1 < cells.size() && leg_open(anchor, cells[far + 1], parked)) ++far;
    if (far + 1 >= cells.size()) break;  // the rest is straight: on to the slot
    anchor = cells[far];
    out.push_back(anchor);
    k = far;
  }
  out.push_back(slot);
  return out;
}

std::optional<EntryPlan> plan_entry(const EntryMap& map, std::uint32_t parked) {
  const int m = map.slot_count();
  if (m == 0 || m > kMaxEntrySlots) return std::nullopt;
  const std::uint32_t full = (1u << m) - 1u;
  parked &= full;
  // reach[S][j]: slot j can be reached with the slots of S parked (-1: not asked yet).
  std::vector<std::int8_t> reach(static_cast<std::size_t>(full + 1) * static_cast<std::size_t>(m), -1);
  auto can = [&](std::uint32_t s, int j) {
    auto& r = reach[static_cast<std::size_t>(s) * static_cast<std::size_t>(m) + static_cast<std::size_t>(j)];
    if (r < 0) r = map.reachable(j, s) ? 1 : 0;
    return r == 1;
  };
  // done[S]: from S parked, every other slot can be filled one at a time.
  std::vector<std::uint8_t> done(full + 1, 0);
  done[full] = 1;
  for (std::uint32_t s = full; s-- > 0;) {
    for (int j = 0; j < m && !done[s]; ++j)
      if (!(s & (1u << j)) && done[s | (1u << j)] && can(s, j)) done[s] = 1;
  }
  // Keep the largest set of the parked slots from which the rest can be filled (lowest mask among equals).
  std::optional<std::uint32_t> keep;
  for (std::uint32_t s = parked;; s = (s - 1) & parked) {
    if (done[s] && (!keep || std::popcount(s) > std::popcount(*keep) ||
                    (std::popcount(s) == std::popcount(*keep) && s < *keep)))
      keep = s;
    if (s == 0) break;
  }
  if (!keep) return std::nullopt;
  EntryPlan plan;
  for (int j = 0; j < m; ++j)
    if (*keep & (1u << j)) plan.order.push_back(j);
  plan.kept = plan.order.size();
  std::uint32_t s = *keep;
  while (s != full) {
    int next = -1;
    for (int j = 0; j < m && next < 0; ++j)
      if (!(s & (1u << j)) && done[s | (1u << j)] && can(s, j)) next = j;
    if (next < 0) return std::nullopt;  // cannot happen: done[s] holds along the way
    plan.order.push_back(next);
    s |= 1u << next;
  }
  return plan;
}

std::vector<Vec3> hold_back_points(const FreeSpace& space, const Vec3& centre, double radius,
                                   const std::vector<Vec3>& from, const std::vector<Vec3>& keep_clear,
                                   double spacing) {
  constexpr int kCircles = 4, kPoints = 64;
  std::vector<Vec3> candidates;
  for (int c = 0; c < kCircles; ++c) {
    const double rho = radius + 0.5 * spacing * c;
    for (int k = 0; k < kPoints; ++k) {
      const double a = 2.0 * std::numbers::pi * k / kPoints;
      Vec3 p = centre;
      p.x() += rho * std::cos(a);
      p.y() += rho * std::sin(a);
      if (!space.clear(p)) continue;
      bool ok = true;
      for (const Vec3& q : keep_clear) ok = ok && (p - q).head<2>().norm() >= spacing;
      if (ok) candidates.push_back(p);
    }
  }
  std::vector<Vec3> chosen;
  std::vector<Vec3> out;
  for (const Vec3& f : from) {
    const Vec3* best = nullptr;
    double best_d = std::numeric_limits<double>::infinity();
    for (const Vec3& p : candidates) {
      bool ok = true;
      for (const Vec3& q : chosen) ok = ok && (p - q).head<2>().norm() >= spacing;
      if (!ok) continue;
      const double d = (p - f).head<2>().norm();
      if (d < best_d) {
        best_d = d;
        best = &p;
      }
    }
    Vec3 h = best ? *best : f;
    h.z() = f.z();
    chosen.push_back(h);
    out.push_back(h);
  }
  return out;
}

}  // namespace ef::dispatch
