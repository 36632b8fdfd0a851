// fleet.count draws its starts (scenario.md, normative): in free cells, each at least one separation from
// every other, and a clear error naming the key when they cannot fit. Checked over all pairs.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cstdint>
#include <string>

#include "core/error.hpp"
#include "scenario/load_scenario.hpp"

using namespace ef;

namespace {

std::string scenario_text(int count, double size, const std::string& extra = "") {
  return fmt::format(R"(version: 1
seed: {}
domain:
  bounds: [[0, {}], [0, {}]]
  cells: [80, 80]
{}demand:
  - {{uavs: 1, rate: 0.01, density: uniform}}
fleet: {{count: {}}}
vehicle: {{separation: 0.5}}
)", count, size, size, extra, count);
}

}  // namespace

TEST(FleetCount, StartsKeepTheSeparationAndStayFree) {
  // 100 UAVs in 40 m x 40 m: independent draws put a pair 0.342 m apart.
  for (int count : {2, 30, 100, 300}) {
    const Scenario sc = parse_scenario(scenario_text(count, 40.0, "  obstacles:\n    - {min: [10, 10], max: [30, 20]}\n"),
                                       "count.yaml", ".");
    ASSERT_EQ(static_cast<int>(sc.vehicles.size()), count);
    for (std::size_t i = 0; i < sc.vehicles.size(); ++i) {
      EXPECT_TRUE(sc.is_free(sc.vehicles[i].start)) << sc.vehicles[i].id;
      for (std::size_t j = i + 1; j < sc.vehicles.size(); ++j)
        ASSERT_GE((sc.vehicles[i].start - sc.vehicles[j].start).norm(), 0.5)
            << "count " << count << ": " << sc.vehicles[i].id << " and " << sc.vehicles[j].id;
    }
  }
}

TEST(FleetCount, ACrowdedDomainStillFitsWhatALatticeHolds) {
  // 60 starts in 4 m x 4 m: random draws jam at about 45, a lattice 0.5 m apart holds up to 81.
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    std::string text = scenario_text(60, 4.0);
    text.replace(text.find("seed: 60"), 8, "seed: " + std::to_string(seed));
    const Scenario sc = parse_scenario(text, "crowded.yaml", ".");
    ASSERT_EQ(sc.vehicles.size(), 60u);
    for (std::size_t i = 0; i < sc.vehicles.size(); ++i) {
      EXPECT_TRUE(sc.is_free(sc.vehicles[i].start));
      for (std::size_t j = i + 1; j < sc.vehicles.size(); ++j)
        ASSERT_GE((sc.vehicles[i].start - sc.vehicles[j].start).norm(), 0.5) << "seed " << seed;
    }
  }
}

TEST(FleetCount, TooManyToFitIsAnErrorNamingTheKey) {
  // 4 m x 4 m holds at most about (4 / 0.5 + 1)^2 = 81 starts half a metre apart.
  try {
    parse_scenario(scenario_text(200, 4.0), "crowd.yaml", ".");
    FAIL() << "200 starts 0.5 m apart cannot fit in 4 m x 4 m";
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("crowd.yaml:8:"), std::string::npos) << what;
    EXPECT_NE(what.find("fleet.count"), std::string::npos) << what;
  }
  // The same count fits in a larger domain.
  EXPECT_NO_THROW(parse_scenario(scenario_text(200, 20.0), "roomy.yaml", "."));
}
