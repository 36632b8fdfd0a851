// The separation judged on the true trajectory at the physics rate (issue 11: "not only at 50 Hz"). At
// each control tick (10 ms) the pairs that could come within the separation before the next one are
// listed: those nearer than separation + (|v_i| + |v_j| + 2 a dt) dt + 1 cm, with a the flight stack's
// horizontal acceleration limit; every 1 ms step then measures only those pairs. A pair farther apart
// cannot close the rest within dt, so the minimum over the listed pairs is the minimum over all.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "core/vec.hpp"

namespace ef::sim {

class SeparationWatch {
 public:
  // `acceleration`: an upper bound of any vehicle's acceleration (m/s^2); `horizon`: the control period (s).
  SeparationWatch(double separation, double acceleration, double horizon)
      : separation_(separation), acceleration_(acceleration), horizon_(horizon) {}

  // At a control tick: the pairs of counted vehicles (counted[i] != 0) to measure until the next one.
  void list_pairs(const std::vector<Vec3>& positions, const std::vector<Vec3>& velocities,
                  const std::vector<std::uint8_t>& counted);
  // At a physics step: the listed pairs at their true positions.
  void measure(const std::vector<Vec3>& positions);

  bool idle() const { return pairs_.empty(); }         // no pair to measure until the next tick
  double min_separation() const { return min_; }       // infinity before any pair
  std::int64_t steps_below() const { return below_; }  // pair-steps closer than the separation

 private:
  double separation_, acceleration_, horizon_;
  std::vector<std::pair<std::size_t, std::size_t>> pairs_;
  double min_ = std::numeric_limits<double>::infinity();
  std::int64_t below_ = 0;
};

}  // namespace ef::sim
