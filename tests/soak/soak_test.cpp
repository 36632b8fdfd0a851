// The soak (issue 12; docs/soak.md): 100 UAVs at about 70 % load, with random failures and recoveries, lost
// links, light turbulence and 5 mm sensing noise. Every event is served, the separation holds at every
// 1 ms step, and the memory after warm-up grows by less than 5 %.
// Size: EVENTFLEET_SOAK_SECONDS simulated seconds of events (default 240: CI; 3600: the full soak).
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "scenario/load_scenario.hpp"
#include "sim/mission.hpp"

using namespace ef;

namespace {

double soak_seconds() {
  const char* s = std::getenv("EVENTFLEET_SOAK_SECONDS");
  return s ? std::atof(s) : 240.0;
}

// Resident memory of this process (bytes), from /proc/self/statm.
double resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  long size = 0, resident = 0;
  statm >> size >> resident;
  return static_cast<double>(resident) * static_cast<double>(::sysconf(_SC_PAGESIZE));
}

Scenario soak_scenario(double until) {
  std::string text = fmt::format(R"(version: 1
name: soak
seed: 11
domain: {{bounds: [[0, 50], [0, 50]], cells: [200, 200]}}
demand:
  - {{uavs: 1, rate: 0.384, density: uniform}}
  - {{uavs: 2, rate: 0.192, density: {{gaussians: [{{mean: [15, 35], sigma: [8, 8], weight: 1.0}}]}}}}
  - {{uavs: 3, rate: 0.0633, density: {{gaussians: [{{mean: [35, 15], sigma: [8, 8], weight: 1.0}}]}}}}
service_time: 60
events: {{poisson: {{until: {}}}}}
sensing: {{position_noise: 0.005}}
wind: {{turbulence: light}}
failures:
  - {{vehicle: uav10, time: 30, kind: link, duration: 20}}
  - {{vehicle: uav55, time: 90, kind: link, duration: 1}}
  - {{vehicle: uav77, time: 150, kind: link, duration: 40}}
fleet:
  vehicles:
)",
                                 until);
  for (int i = 0; i < 100; ++i)
    text += fmt::format("    - {{id: uav{}, start: [{:.2f}, {:.2f}]}}\n", i + 1, 1 + (i % 10) * 4.8, 1 + (i / 10) * 4.8);
  return parse_scenario(text, "soak.yaml", ".");
}

TEST(Soak, HundredUavsAtSeventyPercentLoadLoseNothingKeepTheSeparationAndHoldTheirMemory) {
  const double until = soak_seconds();
  const Scenario sc = soak_scenario(until);
  sim::MissionOptions options;
  options.record_trajectory = false;  // the live ground station's setting: nothing kept per sample
  sim::Mission mission(sc, options);

  // Random failures and recoveries (the ground station's failure toggle), from a fixed seed: every 10 s
  // one UAV may fail for 20-120 s, at most 5 at once.
  std::mt19937_64 rng(2024);
  std::vector<double> back_at(sc.vehicles.size(), -1.0);
  int failures = 0, recoveries = 0;
  const double warm_up = 0.25 * until;
  double rss_warm = 0.0, rss_peak_after = 0.0, busy_sum = 0.0;
  int busy_samples = 0;
  while (!mission.finished()) {
    mission.advance(10.0);
    const double t = mission.time();
    for (std::size_t v = 0; v < back_at.size(); ++v)
      if (back_at[v] >= 0 && t >= back_at[v]) {
        mission.set_failed(static_cast<int>(v), false);
        back_at[v] = -1.0;
        ++recoveries;
      }
    const auto views = mission.vehicles();
    int down = 0, busy = 0;
    for (const auto& view : views) {
      down += view.status == sim::VehicleStatus::failed;
      busy += view.status == sim::VehicleStatus::assigned || view.status == sim::VehicleStatus::serving;
    }
    if (t < until && down < 5 && std::uniform_real_distribution<double>(0, 1)(rng) < 0.5) {
      const auto v = std::uniform_int_distribution<std::size_t>(0, views.size() - 1)(rng);
      if (views[v].status != sim::VehicleStatus::failed) {
        mission.set_failed(static_cast<int>(v), true);
        back_at[v] = t + std::uniform_real_distribution<double>(20, 120)(rng);
        ++failures;
      }
    }
    if (t >= warm_up && t <= until) {
      busy_sum += static_cast<double>(busy) / static_cast<double>(views.size());
      ++busy_samples;
    }
    if (rss_warm == 0.0 && t >= warm_up) rss_warm = resident_bytes();
    if (rss_warm > 0.0) rss_peak_after = std::max(rss_peak_after, resident_bytes());
    ASSERT_LT(t, until + 1800.0) << "the mission did not end";
  }
  const auto m = mission.metrics();
  const double load = busy_samples ? busy_sum / busy_samples : 0.0;
  const double growth = rss_warm > 0.0 ? rss_peak_after / rss_warm - 1.0 : 0.0;
  std::printf("soak: %.0f s of events, mission %.0f s; %d events, %d served, %d unserved; load %.2f; "
              "failures %d, recoveries %d; supervisor holds %d, landings %d; min separation %.4f m (1 kHz), "
              "%lld steps below; RSS %.1f MB after warm-up, peak %.1f MB (%+.2f %%); mean wait %.2f s\n",
              until, mission.time(), m.generated, m.served, m.unserved, load, failures, recoveries,
              m.supervisor_holds, m.supervisor_landings, m.min_separation_1khz,
              static_cast<long long>(m.separation_steps_below), rss_warm / 1e6, rss_peak_after / 1e6, 100 * growth,
              m.mean_waiting_time);
  for (const auto& e : mission.events())
    if (!e.served) std::printf("soak: event %d (t = %.1f s, m = %d) unserved: %s\n", e.id, e.time, e.uavs, e.reason.c_str());
  EXPECT_GT(m.generated, 0.3 * until);
  EXPECT_EQ(m.served, m.generated) << "lost events";
  EXPECT_EQ(m.unserved, 0);
  EXPECT_EQ(m.separation_violations, 0);
  EXPECT_EQ(m.separation_steps_below, 0);
  EXPECT_GT(failures, 0);
  EXPECT_GT(recoveries, 0);
  // About 70 %: 0.70 over the full hour; the CI window, which starts from an idle fleet, runs a little higher.
  EXPECT_GT(load, 0.62);
  EXPECT_LT(load, 0.85);
  EXPECT_LT(growth, 0.05);
}

}  // namespace
