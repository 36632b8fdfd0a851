// The mission's separation figures (sim/metrics.hpp) against the plain loop over every pair, on fleets
// large enough for the bucketed search (more than 64 counted vehicles), over many samples with close
// encounters, vehicles leaving and rejoining the count, and a fleet crowded into one bucket.
#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include "core/rng.hpp"
#include "sim/metrics.hpp"

using namespace ef;

TEST(MissionMeter, SeparationFiguresAreThoseOfEveryPair) {
  Rng rng(77);
  for (int trial = 0; trial < 12; ++trial) {
    const std::size_t n = 40 + rng.below(360);
    const double side = trial % 4 == 3 ? 0.8 : rng.uniform(10, 300);  // the last: all in one bucket
    std::vector<Vec3> p(n);
    for (auto& v : p) v = Vec3(rng.uniform(0, side), rng.uniform(0, side), rng.uniform(0.5, 1.5));
    sim::MissionMeter meter(p, 0.5, false);
    double min_d = std::numeric_limits<double>::infinity();
    int violations = 0;
    std::vector<std::uint8_t> counted(n, 1);
    for (int s = 0; s < 60; ++s) {
      for (std::size_t i = 0; i < n; ++i) {
        p[i] += Vec3(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-0.05, 0.05));
        counted[i] = rng.below(10) != 0;
      }
      // A close encounter now and then: one vehicle next to another.
      if (s % 7 == 3) p[rng.below(n)] = p[rng.below(n)] + Vec3(rng.uniform(-0.4, 0.4), 0.1, 0);
      meter.sample(0.02 * s, p, counted);
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j)
          if (counted[i] && counted[j]) {
            const double d = (p[i] - p[j]).norm();
            min_d = std::min(min_d, d);
            if (d < 0.5) ++violations;
          }
      ASSERT_EQ(meter.min_separation(), min_d) << "trial " << trial << " sample " << s << " n " << n;
      ASSERT_EQ(meter.separation_violations(), violations) << "trial " << trial << " sample " << s << " n " << n;
    }
  }
}
