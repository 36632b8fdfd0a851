// The paper's Figs. 10 and 11 flown with full dynamics: cross-track and separation targets, and the
// negative control (avoidance off must break the separation in the same head-on encounter).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "scenario/load_scenario.hpp"
#include "sim/tracking.hpp"

namespace ef {
namespace {

std::filesystem::path scenario_path(const char* name) {
  return std::filesystem::path(EVENTFLEET_SOURCE_DIR) / "scenarios" / name;
}

TEST(Track, Fig10SingleVehicleTracksTheLissajousFigure) {
  const Scenario scenario = load_scenario(scenario_path("paper-fig10.yaml"));
  const sim::TrackResult result = sim::simulate_track(scenario);
  ASSERT_EQ(result.vehicles.size(), 1u);
  std::printf("[ fig10 ] max cross-track %.4f m, rms %.4f m, duration %.2f s\n", result.vehicles[0].max_cross_track,
              result.vehicles[0].rms_cross_track, result.duration);
  EXPECT_TRUE(result.vehicles[0].completed);
  EXPECT_LE(result.vehicles[0].max_cross_track, 0.05);
}

TEST(Track, Fig11TwoVehiclesPassWithoutBreakingSeparation) {
  const Scenario scenario = load_scenario(scenario_path("paper-fig11.yaml"));
  const sim::TrackResult result = sim::simulate_track(scenario);
  ASSERT_EQ(result.vehicles.size(), 2u);
  for (const auto& v : result.vehicles)
    std::printf("[ fig11 ] %s max cross-track %.4f m, completed %d\n", v.id.c_str(), v.max_cross_track, v.completed);
  std::printf("[ fig11 ] min separation %.4f m, violations %d, duration %.2f s\n", result.min_separation,
              result.separation_violations, result.duration);
  EXPECT_GE(result.min_separation, scenario.vehicle.separation);
  EXPECT_EQ(result.separation_violations, 0);
  for (const auto& v : result.vehicles) EXPECT_TRUE(v.completed) << v.id;
}

// Issue 3's Fig. 11 targets: passing needs a combined offset of one separation, so during the encounter
// each may leave its path by separation/2 + 5 cm; once the other is more than two separations away, 5 cm.
TEST(Track, Fig11CrossTrackDuringAndAfterTheEncounter) {
  const Scenario scenario = load_scenario(scenario_path("paper-fig11.yaml"));
  const sim::TrackResult result = sim::simulate_track(scenario);
  for (const auto& v : result.vehicles) {
    EXPECT_LE(v.max_cross_track, scenario.vehicle.separation / 2 + 0.05) << v.id;
  }
  // Away from the encounter (the other vehicle beyond two separations) the tracking target holds.
  double worst_far = 0.0;
  for (std::size_t k = 0; k < result.times.size(); ++k) {
    const double d = (result.positions[k][0] - result.positions[k][1]).norm();
    if (d > 2.0 * scenario.vehicle.separation)
      for (const auto& v : result.vehicles) worst_far = std::max(worst_far, v.cross_track[k]);
  }
  std::printf("[ fig11 ] max cross-track with the other beyond two separations %.4f m\n", worst_far);
  // The worst case must come from the encounter, or the far condition tests nothing.
  EXPECT_GT(result.vehicles[0].max_cross_track, 0.1);
  EXPECT_LE(worst_far, 0.05);
}

TEST(Track, Fig11WithoutAvoidanceCollides) {
  const Scenario scenario = load_scenario(scenario_path("paper-fig11.yaml"));
  sim::TrackOptions options;
  options.avoidance = false;
  const sim::TrackResult result = sim::simulate_track(scenario, options);
  EXPECT_LT(result.min_separation, scenario.vehicle.separation);
  EXPECT_GT(result.separation_violations, 0);
}

}  // namespace
}  // namespace ef
