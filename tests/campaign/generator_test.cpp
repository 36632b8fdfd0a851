// The mission generator keeps its promises: every seed gives a valid scenario (the product's own parser
// accepts it) inside the ranges of docs/campaign.md, the same seed gives the same text, and the
// geometries that crowd (bursts, repeats, corners, walls, obstacles) are all drawn.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "generator.hpp"
#include "invariants.hpp"
#include "scenario/load_scenario.hpp"

using namespace ef;
using namespace ef::campaign;

namespace {

void expect_valid(std::uint64_t seed, const GeneratorSize& size) {
  const std::string text = generate_mission(seed, size);
  SCOPED_TRACE("seed " + std::to_string(seed) + ":\n" + text);
  Scenario sc;
  ASSERT_NO_THROW(sc = parse_scenario(text, "generated.yaml", "."));
  EXPECT_EQ(sc.seed, seed);
  const double w = sc.domain.hi[0] - sc.domain.lo[0], h = sc.domain.hi[1] - sc.domain.lo[1];
  EXPECT_GE(w, 4.0 - 1e-9);
  EXPECT_LE(w, 20.0 + 1e-9);
  EXPECT_GE(h, 4.0 - 1e-9);
  EXPECT_LE(h, 20.0 + 1e-9);
  for (int d = 0; d < 2; ++d) {
    EXPECT_GE(sc.grid.cell_size(d), 0.2 - 1e-3);
    EXPECT_LE(sc.grid.cell_size(d), 0.5 + 1e-3);
  }
  EXPECT_LE(static_cast<double>(sc.grid.size() - sc.grid.free_count()), 0.15 * static_cast<double>(sc.grid.size()));
  const int n = static_cast<int>(sc.vehicles.size());
  EXPECT_GE(n, size.min_vehicles);
  EXPECT_LE(n, size.max_vehicles);
  for (int i = 0; i < n; ++i) {
    const Vec3& p = sc.vehicles[static_cast<std::size_t>(i)].start;
    EXPECT_TRUE(sc.is_free(p)) << sc.vehicles[static_cast<std::size_t>(i)].id;
    for (const auto& b : sc.domain.obstacles) {
      const double dx = std::max({b.min[0] - p[0], 0.0, p[0] - b.max[0]});
      const double dy = std::max({b.min[1] - p[1], 0.0, p[1] - b.max[1]});
      EXPECT_GT(std::hypot(dx, dy), 0.3 - 1e-9) << "a start beside an obstacle";
    }
    for (int j = 0; j < i; ++j)
      EXPECT_GE((p - sc.vehicles[static_cast<std::size_t>(j)].start).norm(), sc.vehicle.separation - 1e-9) << "starts too close";
  }
  for (const auto& d : sc.demand) EXPECT_LE(d.uavs, std::min(4, n));
  for (const auto& e : sc.scripted_events) {
    EXPECT_LE(e.uavs, std::min(4, n));
    EXPECT_TRUE(sc.is_free(e.position));
  }
  EXPECT_LE(static_cast<int>(sc.failures.size()), n / 3);
  ASSERT_TRUE(sc.duration.has_value());
  EXPECT_GE(*sc.duration, size.min_duration);
  EXPECT_LE(*sc.duration, size.max_duration);
  ASSERT_TRUE(sc.poisson_until.has_value());
  EXPECT_EQ(text, generate_mission(seed, size)) << "the same seed must give the same mission";
}

}  // namespace

TEST(Generator, EverySeedGivesAValidScenarioInRange) {
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    expect_valid(seed, ci_size());
    expect_valid(seed, long_size());
    if (HasFailure()) return;
  }
}

TEST(Generator, DrawsTheGeometriesThatCrowd) {
  int bursts = 0, repeats = 0, near_wall = 0, near_obstacle = 0, obstacles = 0, failures = 0, gaussians = 0;
  std::set<std::string> texts;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    const std::string text = generate_mission(seed, ci_size());
    texts.insert(text);
    const Scenario sc = parse_scenario(text, "generated.yaml", ".");
    obstacles += !sc.domain.obstacles.empty();
    failures += !sc.failures.empty();
    for (const auto& d : sc.demand) gaussians += !d.density.uniform;
    const auto& ev = sc.scripted_events;
    for (std::size_t a = 0; a < ev.size(); ++a) {
      const Vec3& p = ev[a].position;
      const double wall = std::min({p[0] - sc.domain.lo[0], sc.domain.hi[0] - p[0], p[1] - sc.domain.lo[1], sc.domain.hi[1] - p[1]});
      near_wall += wall < 0.2 + 1e-9;
      for (const auto& b : sc.domain.obstacles) {
        const double dx = std::max({b.min[0] - p[0], 0.0, p[0] - b.max[0]});
        const double dy = std::max({b.min[1] - p[1], 0.0, p[1] - b.max[1]});
        near_obstacle += std::hypot(dx, dy) < 0.15 + 1e-9;
      }
      for (std::size_t b = a + 1; b < ev.size(); ++b) {
        const double d = (p - ev[b].position).norm();
        repeats += d == 0.0;
        bursts += d > 0.0 && ev[a].time == ev[b].time && d < 2.0 * ring_radius(2, sc.vehicle.separation);
      }
    }
  }
  EXPECT_EQ(texts.size(), 200u) << "two seeds gave the same mission";
  EXPECT_GT(bursts, 20);
  EXPECT_GT(repeats, 20);
  EXPECT_GT(near_wall, 20);
  EXPECT_GT(near_obstacle, 10);
  EXPECT_GT(obstacles, 100);
  EXPECT_GT(failures, 40);
  EXPECT_GT(gaussians, 50);
}
