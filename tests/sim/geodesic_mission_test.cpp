// Issue 16 in the mission: geodesic coverage on a Moving AI map (tests/scenarios/geodesic/den312d.yaml,
// the map from the outside data, EVENTFLEET_SHARED_DATA; skipped without it). The mission's invariants
// hold with the geodesic cost as with the Euclidean one, and its coverage bound is the geodesic one.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "group/coverage/coverage_problem.hpp"
#include "scenario/load_scenario.hpp"
#include "sim/mission.hpp"

using namespace ef;
namespace fs = std::filesystem;

namespace {

// The scenario's text with its map path pointed at the configured outside data.
std::string den312d_text(const fs::path& map, const char* distance) {
  std::ifstream in(std::string(EVENTFLEET_SOURCE_DIR) + "/tests/scenarios/geodesic/den312d.yaml");
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  const std::string key = "map: ../../../../shared/data/movingai/maps/dao/den312d.map";
  const auto at = text.find(key);
  if (at == std::string::npos) return {};
  text.replace(at, key.size(), "map: " + map.string());
  const std::string cost = "distance: geodesic";
  text.replace(text.find(cost), cost.size(), std::string("distance: ") + distance);
  return text;
}

}  // namespace

TEST(GeodesicMission, MapMissionServesEveryEventAndKeepsTheSeparation) {
  const fs::path map = fs::path(EVENTFLEET_SHARED_DATA) / "movingai/maps/dao/den312d.map";
  if (!fs::exists(map)) GTEST_SKIP() << "Moving AI data not found: " << map;
  double bound[2] = {0, 0};
  const char* kinds[2] = {"euclidean", "geodesic"};
  for (int k = 0; k < 2; ++k) {
    SCOPED_TRACE(kinds[k]);
    const std::string text = den312d_text(map, kinds[k]);
    ASSERT_FALSE(text.empty()) << "the scenario's map key changed";
    const Scenario sc = parse_scenario(text, "den312d.yaml", ".");
    ASSERT_EQ(sc.distance, k ? DistanceKind::geodesic : DistanceKind::euclidean);
    sim::MissionOptions options;
    options.record_trajectory = false;
    options.duration = 400.0;
    sim::Mission mission(sc, options);
    while (!mission.finished()) mission.advance(10.0);
    const auto m = mission.metrics();
    std::printf("den312d, %s: %d events, %d served, mean wait %.2f s, coverage bound %.2f s, closest %.3f m\n", kinds[k],
                m.generated, m.served, m.mean_waiting_time, mission.coverage_bound(), m.min_separation_1khz);
    EXPECT_GT(m.generated, 10);
    // Events still on their way at the duration count as unserved with a reason; none is lost or given up.
    EXPECT_EQ(m.generated, m.served + m.unserved);
    EXPECT_GE(m.served, m.generated - 2);
    EXPECT_EQ(m.stall_rejections, 0);
    EXPECT_EQ(m.planning_failures, 0);
    EXPECT_EQ(m.separation_steps_below, 0);
    bound[k] = mission.coverage_bound();
  }
  // The geodesic distance is never shorter than the straight one, so neither is its travel-time bound
  // (each the optimiser's, on its own cost): a Euclidean bound on this map is optimistic.
  EXPECT_GT(bound[1], bound[0]);
}
