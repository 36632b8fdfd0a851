// The mission's measurements; see metrics.hpp.
#include "sim/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace ef::sim {

WaitingStats waiting_stats(std::vector<double> waits) {
  WaitingStats out;
  if (waits.empty()) return out;
  out.mean = std::accumulate(waits.begin(), waits.end(), 0.0) / static_cast<double>(waits.size());
  std::sort(waits.begin(), waits.end());
  const auto rank = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(waits.size())));
  out.p95 = waits[std::clamp<std::size_t>(rank, 1, waits.size()) - 1];
  return out;
}

MissionMeter::MissionMeter(std::vector<Vec3> starts, double separation, bool record_trajectory)
    : last_(std::move(starts)), distance_(last_.size(), 0.0), separation_(separation), record_(record_trajectory) {}

void MissionMeter::moved(std::size_t vehicle, const Vec3& position) {
  distance_[vehicle] += (position - last_[vehicle]).norm();
  last_[vehicle] = position;
}

void MissionMeter::sample(double time, const std::vector<Vec3>& positions, const std::vector<std::uint8_t>& counted) {
  auto check = [&](std::size_t i, std::size_t j) {  // i < j, as the plain loop visits them
    const double d = (positions[i] - positions[j]).norm();
    min_separation_ = std::min(min_separation_, d);
    if (d < separation_) ++violations_;
  };
  // Only pairs closer than both the separation and the smallest distance so far can change either
  // figure, so once a smallest distance is known, pairs are looked for in buckets of that size in x, y:
  // a pair in buckets that are not neighbours is farther apart than that. O(n) a sample instead of
  // O(n^2) for a fleet spread out; the same figures as the plain loop over all pairs.
  const double reach = std::max(min_separation_, separation_) * (1.0 + 1e-9);
  double lo_x = std::numeric_limits<double>::infinity(), lo_y = lo_x, hi_x = -lo_x, hi_y = -lo_x;
  std::size_t n = 0;
  for (std::size_t i = 0; i < positions.size(); ++i)
    if (counted[i]) {
      ++n;
      lo_x = std::min(lo_x, positions[i].x());
      hi_x = std::max(hi_x, positions[i].x());
      lo_y = std::min(lo_y, positions[i].y());
      hi_y = std::max(hi_y, positions[i].y());
    }
  if (n <= 64 || !std::isfinite(reach)) {
    for (std::size_t i = 0; i < positions.size(); ++i) {
      if (!counted[i]) continue;
      for (std::size_t j = i + 1; j < positions.size(); ++j)
        if (counted[j]) check(i, j);
    }
  } else {
    const double cell = std::max(reach, std::max(hi_x - lo_x, hi_y - lo_y) / 1024.0);
    const auto nx = static_cast<std::size_t>((hi_x - lo_x) / cell) + 1;
    const auto ny = static_cast<std::size_t>((hi_y - lo_y) / cell) + 1;
    auto bucket_of = [&](const Vec3& p, std::size_t& bx, std::size_t& by) {
      bx = std::min(nx - 1, static_cast<std::size_t>((p.x() - lo_x) / cell));
      by = std::min(ny - 1, static_cast<std::size_t>((p.y() - lo_y) / cell));
    };
    head_.assign(nx * ny, -1);
    next_.resize(positions.size());
    for (std::size_t i = 0; i < positions.size(); ++i) {
      if (!counted[i]) continue;
      std::size_t bx, by;
      bucket_of(positions[i], bx, by);
      next_[i] = head_[by * nx + bx];
      head_[by * nx + bx] = static_cast<int>(i);
    }
    for (std::size_t i = 0; i < positions.size(); ++i) {
      if (!counted[i]) continue;
      std::size_t bx, by;
      bucket_of(positions[i], bx, by);
      for (std::size_t y = by > 0 ? by - 1 : 0; y <= std::min(ny - 1, by + 1); ++y)
        for (std::size_t x = bx > 0 ? bx - 1 : 0; x <= std::min(nx - 1, bx + 1); ++x)
          for (int j = head_[y * nx + x]; j >= 0; j = next_[static_cast<std::size_t>(j)])
            if (static_cast<std::size_t>(j) > i) check(i, static_cast<std::size_t>(j));
    }
  }
  if (record_)
    for (std::size_t i = 0; i < positions.size(); ++i) trajectory_.push_back({time, static_cast<int>(i), positions[i]});
}

double MissionMeter::distance_flown() const {
  double total = 0.0;
  for (double d : distance_) total += d;
  return total;
}

}  // namespace ef::sim
