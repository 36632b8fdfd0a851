// The physics-rate separation watch against brute force: random fleets on smooth random flights (bounded
// acceleration), every pair measured at every 1 ms step, listed at 10 ms ticks as the mission does.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "sim/separation_watch.hpp"

using namespace ef;

TEST(SeparationWatch, EqualsBruteForceAtEveryStep) {
  constexpr double kSeparation = 0.5, kAcceleration = 4.0, kStep = 0.001;
  for (std::uint32_t seed = 1; seed <= 40; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    const int n = 2 + static_cast<int>(seed % 9);
    const double side = 0.6 * std::sqrt(static_cast<double>(n));  // crowded: pairs come near often
    std::vector<Vec3> p(static_cast<std::size_t>(n)), v(p.size(), Vec3::Zero()), a(p.size(), Vec3::Zero());
    for (auto& x : p) x = Vec3(side * unit(rng), side * unit(rng), 0.1 * unit(rng));
    std::vector<std::uint8_t> counted(p.size(), 1);
    counted[0] = seed % 3 == 0 ? 0 : 1;  // a landed vehicle is not counted
    sim::SeparationWatch watch(kSeparation, kAcceleration, 0.010);
    double brute_min = std::numeric_limits<double>::infinity();
    std::int64_t brute_below = 0;
    for (int step = 0; step < 4000; ++step) {
      if (step % 10 == 0) watch.list_pairs(p, v, counted);
      if (step % 100 == 0)
        for (auto& x : a) x = kAcceleration / std::sqrt(3.0) * Vec3(unit(rng), unit(rng), unit(rng));
      for (std::size_t i = 0; i < p.size(); ++i) {
        v[i] += a[i] * kStep;
        if (v[i].norm() > 1.5) v[i] *= 1.5 / v[i].norm();
        p[i] += v[i] * kStep;
      }
      watch.measure(p);
      for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t j = i + 1; j < p.size(); ++j) {
          if (!counted[i] || !counted[j]) continue;
          const double d = (p[i] - p[j]).norm();
          brute_min = std::min(brute_min, d);
          brute_below += d < kSeparation ? 1 : 0;
        }
    }
    EXPECT_EQ(watch.steps_below(), brute_below) << "seed " << seed << ", n = " << n;
    if (brute_min < kSeparation + 0.01) EXPECT_DOUBLE_EQ(watch.min_separation(), brute_min) << "seed " << seed;
    else EXPECT_GE(watch.min_separation(), kSeparation + 0.01 - 1e-12) << "seed " << seed;
  }
}
