// The mission's measurements; see metrics.hpp.
#include "sim/metrics.hpp"

#include <algorithm>
#include <cmath>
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
  for (std::size_t i = 0; i < positions.size(); ++i) {
    if (!counted[i]) continue;
    for (std::size_t j = i + 1; j < positions.size(); ++j) {
      if (!counted[j]) continue;
      const double d = (positions[i] - positions[j]).norm();
      min_separation_ = std::min(min_separation_, d);
      if (d < separation_) ++violations_;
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
