// The progress watch against hand-made distance histories: steady approach is never a stall, standing
// still (or creeping by less than min_progress) is one after exactly stall_time, once per stall_time.
#include <gtest/gtest.h>

#include "group/dispatch/progress_monitor.hpp"

using namespace ef::dispatch;

TEST(ProgressMonitor, ApproachingIsNeverAStall) {
  ProgressMonitor m(1, {8.0, 0.05});
  for (int k = 0; k <= 600; ++k) EXPECT_FALSE(m.observe(0, 0.1 * k, 60.0 - 0.1 * k * 0.6)) << "t = " << 0.1 * k;
}

TEST(ProgressMonitor, StandingStillStallsAfterStallTimeAndAgainAfterAnother) {
  ProgressMonitor m(2, {8.0, 0.05});
  std::vector<double> stalls;
  for (int k = 0; k <= 250; ++k) {
    const double t = 0.1 * k;
    // Vehicle 0 creeps by 0.01 m per second: less than min_progress in any 4 s, so no progress at all.
    if (m.observe(0, t, 3.0 - 0.01 * t / 8.0)) stalls.push_back(t);
    EXPECT_FALSE(m.observe(1, t, 3.0 - 0.2 * t)) << "vehicle 1 approaches at 0.2 m/s";
  }
  ASSERT_EQ(stalls.size(), 3u);
  EXPECT_NEAR(stalls[0], 8.0, 1e-9);
  EXPECT_NEAR(stalls[1], 16.0, 1e-9);
  EXPECT_NEAR(stalls[2], 24.0, 1e-9);
}

TEST(ProgressMonitor, ANewGoalRestartsTheClock) {
  ProgressMonitor m(1, {8.0, 0.05});
  for (int k = 0; k < 70; ++k) EXPECT_FALSE(m.observe(0, 0.1 * k, 2.0));
  m.reset(0, 7.0);
  for (int k = 70; k < 150; ++k) EXPECT_FALSE(m.observe(0, 0.1 * k, 2.0)) << "t = " << 0.1 * k;
  EXPECT_TRUE(m.observe(0, 15.1, 2.0));
}
