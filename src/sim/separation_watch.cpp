// The physics-rate separation watch; see separation_watch.hpp.
#include "sim/separation_watch.hpp"

#include <algorithm>

namespace ef::sim {

void SeparationWatch::list_pairs(const std::vector<Vec3>& positions, const std::vector<Vec3>& velocities,
                                 const std::vector<std::uint8_t>& counted) {
  pairs_.clear();
  const double dt = horizon_;
  double fastest = 0.0;
  for (std::size_t i = 0; i < positions.size(); ++i)
    if (counted[i]) fastest = std::max(fastest, velocities[i].norm());
  // Sorted by x: a pair farther apart in x than the largest reach cannot be listed.
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < positions.size(); ++i)
    if (counted[i]) order.push_back(i);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return positions[a].x() != positions[b].x() ? positions[a].x() < positions[b].x() : a < b;
  });
  const double widest = separation_ + (2.0 * fastest + 2.0 * acceleration_ * dt) * dt + 0.01;
  for (std::size_t a = 0; a < order.size(); ++a) {
    const std::size_t i = order[a];
    for (std::size_t b = a + 1; b < order.size(); ++b) {
      const std::size_t j = order[b];
      if (positions[j].x() - positions[i].x() > widest) break;
      const double reach =
          separation_ + (velocities[i].norm() + velocities[j].norm() + 2.0 * acceleration_ * dt) * dt + 0.01;
      if ((positions[i] - positions[j]).squaredNorm() <= reach * reach) pairs_.emplace_back(std::min(i, j), std::max(i, j));
    }
  }
  std::sort(pairs_.begin(), pairs_.end());
}

void SeparationWatch::measure(const std::vector<Vec3>& positions) {
  for (const auto& [i, j] : pairs_) {
    const double d = (positions[i] - positions[j]).norm();
    min_ = std::min(min_, d);
    if (d < separation_) ++below_;
  }
}

}  // namespace ef::sim
