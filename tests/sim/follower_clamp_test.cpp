// The Individual System's follower clamp (IndividualConfig::space): whatever its path says, every set-point
// control() returns keeps the wall clearance, and where it was clamped at a wall its velocity does not point
// into that wall. Judged by brute force (tests/core/brute_walls.hpp); the negative control is the same
// flight without the space, whose set-points cross the walls. No safety filter: the clamp alone.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <vector>

#include "../core/brute_walls.hpp"
#include "core/free_space.hpp"
#include "core/grid.hpp"
#include "core/scenario.hpp"
#include "individual/control/flight_stack.hpp"
#include "individual/individual_system.hpp"

namespace ef {
namespace {

using testing_walls::BruteWalls;

constexpr double kClearance = 0.05;  // the avoidance's wall clearance (AvoidanceConfig::wall_clearance)

// An 8 m x 4 m domain of 0.5 m cells with a box in the middle, rasterised as a scenario does
// (scenario.md, "Discretisation"), and a second box that covers part of free cells only.
struct World {
  Grid grid{2, {0, 0, 0}, {8, 4, 0}, {16, 8, 1}};
  std::vector<Box> boxes{Box{Vec3(3.1, 1.2, 0), Vec3(4.9, 2.8, 0)}, Box{Vec3(6.1, 0.4, 0), Vec3(6.35, 1.1, 0)}};
  World() {
    for (const Box& b : boxes) grid.block_box(b);
  }
};

struct Followed {
  int setpoints = 0, not_clear = 0, clamped_at_one_wall = 0, into_the_wall = 0;
};

// The brute-force distance's gradient, by central differences: the unit normal away from the nearest wall
// where that wall is one (its norm is below 1 where two walls meet at the same distance, in a corner).
Vec3 away_from_wall(const BruteWalls& brute, const Vec3& p) {
  const double h = 1e-6;
  Vec3 g = Vec3::Zero();
  for (int d = 0; d < 2; ++d) {
    Vec3 e = Vec3::Zero();
    e[d] = h;
    g[d] = (brute.distance(p + e) - brute.distance(p - e)) / (2 * h);
  }
  return g;
}

Followed follow(const std::vector<Vec3>& path, bool clamp, double seconds) {
  const World world;
  const BruteWalls brute(world.grid, world.boxes);
  individual::IndividualConfig config = individual::individual_config(VehicleConfig{});
  if (clamp) config.space = std::make_shared<const FreeSpace>(world.grid, world.boxes, kClearance);
  individual::IndividualSystem uav(0, "a", config, path.front());
  uav.follow(path);
  Followed run;
  Setpoint sp;
  const int steps = static_cast<int>(std::lround(seconds / control::FlightStack::step_seconds));
  for (int k = 0; k < steps; ++k) {
    if (k % control::FlightStack::position_period == 0) {
      sp = uav.control();
      ++run.setpoints;
      if (!brute.clear(sp.position, kClearance)) {
        ++run.not_clear;
      } else if (const Vec3 away = away_from_wall(brute, sp.position);
                 std::abs(brute.distance(sp.position) - kClearance) < 1e-6 && away.norm() > 1.0 - 1e-6) {
        // Clamped at one wall: no motion into it.
        ++run.clamped_at_one_wall;
        run.into_the_wall += away.dot(sp.velocity) < -1e-9;
      }
    }
    uav.step(sp);
  }
  return run;
}

TEST(FollowerClamp, EverySetpointKeepsTheClearanceWhateverThePath) {
  const std::vector<std::vector<Vec3>> paths{
      {Vec3(1.0, 2.0, 1.0), Vec3(7.0, 2.0, 1.0)},                       // straight through the box
      {Vec3(1.0, 0.6, 1.0), Vec3(4.0, 2.0, 1.0), Vec3(7.5, 3.5, 1.0)},  // a waypoint inside it
      {Vec3(5.5, 0.75, 1.0), Vec3(7.5, 0.75, 1.0)},                     // through the small box
      {Vec3(6.0, 3.0, 1.0), Vec3(9.0, 3.3, 1.0)},                       // out of the domain
      {Vec3(2.0, 3.5, 1.0), Vec3(2.0, 4.6, 1.0), Vec3(0.5, 4.6, 1.0)},  // along outside the top side
  };
  for (std::size_t k = 0; k < paths.size(); ++k) {
    const Followed on = follow(paths[k], true, 10.0);
    const Followed off = follow(paths[k], false, 10.0);
    EXPECT_EQ(on.not_clear, 0) << "path " << k << ": " << on.not_clear << " of " << on.setpoints << " set-points";
    EXPECT_GT(on.clamped_at_one_wall, 10) << "path " << k << ": the clamp never acted";
    EXPECT_EQ(on.into_the_wall, 0) << "path " << k << ": clamped set-points moving into their wall";
    EXPECT_GT(off.not_clear, 10) << "path " << k << ": the negative control kept the clearance";
    std::printf("[ path %zu ] %d set-points, %d not clear, %d clamped at one wall (%d moving into it); without the "
                "space %d not clear\n",
                k, on.setpoints, on.not_clear, on.clamped_at_one_wall, on.into_the_wall, off.not_clear);
  }
}

}  // namespace
}  // namespace ef
