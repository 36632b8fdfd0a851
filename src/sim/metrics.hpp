// What a mission measures, always on the true states of the simulated vehicles: the separation of every
// pair of flying vehicles, the distance each flies, the 50 Hz trajectory, and the waiting-time statistics.
// It only observes; nothing in it feeds back into the mission.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/vec.hpp"

namespace ef::sim {

// One row of trajectory.csv (cli.md, `track`): a vehicle's position at a 50 Hz sample.
struct TrajectorySample {
  double time = 0.0;
  int vehicle = -1;
  Vec3 position = Vec3::Zero();
};

struct WaitingStats {
  double mean = 0.0;
  double p95 = 0.0;  // nearest-rank
};
// Mean and nearest-rank 95th percentile of the waiting times (zeros when there are none).
WaitingStats waiting_stats(std::vector<double> waits);

class MissionMeter {
 public:
  // `starts`: where each vehicle is at time 0 (flight coordinates).
  MissionMeter(std::vector<Vec3> starts, double separation, bool record_trajectory);

  // A vehicle's position at a control tick: adds the distance flown since its last one.
  void moved(std::size_t vehicle, const Vec3& position);
  // A sample: every pair of vehicles with counted[i] != 0 is checked against the separation, and the
  // trajectory (when recorded) takes every vehicle's position. O(n) for a spread-out fleet (pairs are
  // sought in buckets of the smallest distance so far), the figures those of all pairs.
  void sample(double time, const std::vector<Vec3>& positions, const std::vector<std::uint8_t>& counted);

  // The smallest centre-to-centre distance seen (infinity before any pair).
  double min_separation() const { return min_separation_; }
  int separation_violations() const { return violations_; }
  double distance_flown(std::size_t vehicle) const { return distance_[vehicle]; }
  double distance_flown() const;
  const std::vector<TrajectorySample>& trajectory() const { return trajectory_; }

 private:
  std::vector<Vec3> last_;
  std::vector<double> distance_;
  double separation_;
  bool record_;
  double min_separation_ = std::numeric_limits<double>::infinity();
  int violations_ = 0;
  std::vector<TrajectorySample> trajectory_;
  std::vector<int> head_, next_;  // sample(): the buckets' lists, kept between samples
};

}  // namespace ef::sim
