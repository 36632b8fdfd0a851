// The safety filter's wall barrier (FreeSpace): a lone vehicle flown with the full quadcopter model along
// paths that run out of the domain, through an obstacle box and through blocked cells stays inside the
// free part at every 1 ms step; a vehicle pressed against the walls by its neighbours (a sweep of sides and
// corners, random crowds near the sides and a box, and flown) keeps every wall's condition
// dh/dt >= -gamma_w h_w (the walls win). Each with the negative control: without the walls the same run
// leaves the free part, the same commands break the condition. Distances are judged by brute force
// (tests/core/brute_walls.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "../core/brute_walls.hpp"
#include "core/free_space.hpp"
#include "core/grid.hpp"
#include "core/rng.hpp"
#include "core/scenario.hpp"
#include "individual/avoidance/avoidance_config.hpp"
#include "individual/avoidance/safety_filter.hpp"
#include "individual/control/flight_stack.hpp"
#include "individual/individual_system.hpp"

namespace ef::avoidance {
namespace {

using testing_walls::BruteWalls;

// The world of the flights: an 8 m x 4 m domain of 0.5 m cells, two blocked cells ([1, 2] x [3, 3.5]) and a
// box that is not aligned to the cells.
struct World {
  Grid grid{2, {0, 0, 0}, {8, 4, 0}, {16, 8, 1}};
  std::vector<Box> boxes{Box{Vec3(4.2, 1.6, 0), Vec3(5.0, 2.6, 0)}};
  World() {
    grid.set_blocked(grid.index(2, 6), true);
    grid.set_blocked(grid.index(3, 6), true);
  }
};

struct Flight {
  double closest = std::numeric_limits<double>::infinity();  // to the nearest wall, over the steps in the free part
  int outside_steps = 0;                                      // steps outside the domain or in a solid
  Vec3 end = Vec3::Zero();
};

// One vehicle (the default crazyflie2 and gains, its follower's reference NOT clamped: IndividualConfig::space
// stays null) follows `path`; the safety filter, with or without the walls, runs at 100 Hz between its
// follower and its flight stack, as src/sim/mission.cpp wires them; the dynamics run at 1 kHz.
Flight fly(const std::vector<Vec3>& path, bool walls, double seconds) {
  const World world;
  const VehicleConfig vehicle;
  const AvoidanceConfig config = avoidance_config(vehicle);
  auto space = std::make_shared<const FreeSpace>(world.grid, world.boxes, config.wall_clearance);
  SafetyFilter filter(config, walls ? space : nullptr);
  const individual::IndividualConfig individual = individual::individual_config(vehicle);
  EXPECT_EQ(individual.space, nullptr);
  individual::IndividualSystem uav(0, "lone", individual, path.front());
  uav.follow(path);
  const BruteWalls brute(world.grid, world.boxes);
  std::vector<VehicleState> states(1);
  std::vector<Setpoint> setpoints(1);
  Flight out;
  const int steps = static_cast<int>(std::lround(seconds / control::FlightStack::step_seconds));
  for (int k = 0; k < steps; ++k) {
    if (k % control::FlightStack::position_period == 0) {
      states[0] = uav.state();
      setpoints[0] = uav.control();
      filter.filter(states, setpoints);
    }
    uav.step(setpoints[0]);
    const Vec3 p = uav.state().position;
    if (!brute.in_domain(p) || brute.in_solid(p)) {
      ++out.outside_steps;
    } else {
      out.closest = std::min(out.closest, brute.distance(p));
    }
  }
  out.end = uav.state().position;
  return out;
}

TEST(WallBarrier, ALoneVehicleFlownOutOfTheFreePartStaysIn) {
  struct Case {
    const char* name;
    std::vector<Vec3> path;  // flight coordinates, at the 1 m altitude
  };
  const std::vector<Case> cases{
      {"out through a side", {Vec3(6.0, 1.0, 1.0), Vec3(10.0, 1.0, 1.0)}},
      {"out through a corner", {Vec3(6.0, 2.0, 1.0), Vec3(9.5, 5.5, 1.0)}},
      {"through the box", {Vec3(2.0, 2.1, 1.0), Vec3(7.0, 2.1, 1.0)}},
      {"through the box's corner", {Vec3(2.5, 0.8, 1.0), Vec3(6.5, 3.4, 1.0)}},
      {"through the blocked cells", {Vec3(1.5, 1.5, 1.0), Vec3(1.5, 5.0, 1.0)}},
  };
  for (const Case& c : cases) {
    const Flight on = fly(c.path, true, 8.0);
    const Flight off = fly(c.path, false, 8.0);
    // With the walls: never out, never nearer than 0 to a wall, and (the clearance absorbing the velocity
    // tracking's lag) never nearer than half the clearance; and it did press against the wall.
    EXPECT_EQ(on.outside_steps, 0) << c.name << ": steps outside the free part";
    EXPECT_GT(on.closest, 0.0) << c.name;
    EXPECT_GE(on.closest, 0.5 * avoidance_config(VehicleConfig{}).wall_clearance) << c.name;
    EXPECT_LT(on.closest, 0.1) << c.name << ": the vehicle never came near the wall (the run checks nothing)";
    // Without: the same run leaves the free part.
    EXPECT_GT(off.outside_steps, 100) << c.name << ": the negative control stayed in";
    std::printf("[ %-26s ] closest to a wall %.4f m with the walls (clearance 0.05 m), ends at (%.3f, %.3f); "
                "without them %d ms outside\n",
                c.name, on.closest, on.end.x(), on.end.y(), off.outside_steps);
  }
}

// The wall condition for one command against each side of the domain [0, 6] x [0, 4]: the smallest
// n . v + gamma_w (d - clearance) over the sides (>= 0: dh/dt >= -gamma_w h_w holds for every side), with
// v = v_sp + k (p_sp - p), the velocity the position loop will command.
double wall_slack(const AvoidanceConfig& config, const VehicleState& state, const Setpoint& sp, double clearance) {
  const Vec3 v = sp.velocity + config.position_gain * (sp.position - state.position);
  const Vec3& p = state.position;
  const double g = config.wall_gain;
  return std::min({v.x() + g * (p.x() - clearance), -v.x() + g * (6.0 - p.x() - clearance),
                   v.y() + g * (p.y() - clearance), -v.y() + g * (4.0 - p.y() - clearance)});
}

// A vehicle next to the domain's side x = 0, or in its corner (0, 0), and one or two neighbours inside its
// safety distance on the open side, closing in (passive: the vehicle answers for all of it; or active, with
// a reference towards it). The neighbours' constraints ask the vehicle to move into the wall; with the walls
// it must not (the walls win where both cannot hold).
TEST(WallBarrier, AVehiclePinnedBetweenAWallAndANeighbourKeepsTheWall) {
  const Grid grid(2, {0, 0, 0}, {6, 4, 0}, {12, 8, 1});
  AvoidanceConfig config;
  const auto space = std::make_shared<const FreeSpace>(grid, std::vector<Box>{}, config.wall_clearance);
  const double clearance = space->clearance();
  ASSERT_EQ(clearance, config.wall_clearance);
  SafetyFilter walled(config, space), open(config);
  int checked = 0, broken_without = 0, capped_inside = 0;
  double worst_capped = 0.0;
  for (const bool corner : {false, true})
    for (const int neighbours : {1, 2})
      for (const double x : {0.01, 0.04, 0.05, 0.07, 0.1, 0.2})
        for (const double gap : {0.15, 0.3, 0.45, 0.52})
          for (const double degrees : {0.0, 25.0, -25.0, 55.0})
            for (const double closing : {0.0, 0.4, 1.0})
              for (const bool passive : {true, false}) {
                const std::size_t n = 1 + static_cast<std::size_t>(neighbours);
                std::vector<VehicleState> states(n);
                std::vector<Setpoint> setpoints(n);
                states[0].position = Vec3(x, corner ? x : 2.0, 1.0);
                setpoints[0].position = states[0].position;  // holding its place
                for (std::size_t j = 1; j < n; ++j) {
                  // Straight out of the side (or the corner's diagonal), turned by `degrees`; the second
                  // neighbour 40 degrees further round.
                  const double a = (degrees + (corner ? 45.0 : 0.0) + 40.0 * static_cast<double>(j - 1)) *
                                   std::numbers::pi / 180.0;
                  const Vec3 towards(-std::cos(a), -std::sin(a), 0.0);  // from the neighbour to the vehicle
                  states[j].position = states[0].position - gap * towards;
                  states[j].velocity = closing * towards;
                  setpoints[j].position = states[j].position;
                  setpoints[j].velocity = closing * towards;
                }
                std::vector<std::uint8_t> marks(n, passive ? 1 : 0);
                marks[0] = 0;
                std::vector<Setpoint> with = setpoints, without = setpoints;
                walled.filter(states, with, marks);
                open.filter(states, without, marks);
                const double slack = wall_slack(config, states[0], with[0], clearance);
                const Vec3 command = with[0].velocity + config.position_gain * (with[0].position - states[0].position);
                const std::string where = std::string(corner ? "corner" : "side") + ", " +
                                          std::to_string(neighbours) + " neighbours, x " + std::to_string(x) +
                                          " gap " + std::to_string(gap) + " angle " + std::to_string(degrees) +
                                          " closing " + std::to_string(closing) + (passive ? " passive" : " active");
                if (x >= clearance || command.norm() < config.max_speed - 1e-9) {
                  EXPECT_GE(slack, -1e-7) << where << ": command (" << command.transpose() << ")";
                } else {
                  // Inside the clearance a command capped at max_speed (filter_setpoint scales it towards
                  // zero) may leave less than the wall's positive bound; it must still move away from it.
                  EXPECT_GT(command.x(), 0.0) << where << ": command (" << command.transpose() << ")";
                  if (corner) {
                    EXPECT_GT(command.y(), 0.0) << where << ": command (" << command.transpose() << ")";
                  }
                  ++capped_inside;
                  worst_capped = std::min(worst_capped, slack);
                }
                broken_without += wall_slack(config, states[0], without[0], clearance) < -1e-3;
                ++checked;
              }
  EXPECT_EQ(checked, 2 * 2 * 6 * 4 * 4 * 3 * 2);
  // The negative control: without the walls the neighbours push it through the wall's condition.
  EXPECT_GT(broken_without, checked / 4);
  std::printf("[ pinned ] %d commands keep the walls (%d inside the clearance capped at max_speed, short of the "
              "bound by %.4f m/s at most, moving away); without the walls %d break their condition\n",
              checked, capped_inside, -worst_capped, broken_without);
}

// The same flown: a vehicle hovering 0.15 m from the side x = 0 (full dynamics, filtered at 100 Hz) and a
// passive neighbour that comes in at `speed` to 0.3 m from the side and stays. With the walls the vehicle
// stays in the domain; without them it is pushed out.
double pinned_flight_smallest_x(bool walls, double speed) {
  const double stop = 0.3;
  const Grid grid(2, {0, 0, 0}, {6, 4, 0}, {12, 8, 1});
  const VehicleConfig vehicle;
  const AvoidanceConfig config = avoidance_config(vehicle);
  SafetyFilter filter(config, walls ? std::make_shared<const FreeSpace>(grid, std::vector<Box>{}, config.wall_clearance)
                                    : nullptr);
  individual::IndividualSystem uav(0, "pinned", individual::individual_config(vehicle), Vec3(0.15, 2.0, 1.0));
  std::vector<VehicleState> states(2);
  std::vector<Setpoint> setpoints(2);
  const std::vector<std::uint8_t> marks{0, 1};
  double smallest = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 6000; ++k) {
    const double t = k * control::FlightStack::step_seconds;
    if (k % control::FlightStack::position_period == 0) {
      states[0] = uav.state();
      states[1].position = Vec3(std::max(stop, 1.2 - speed * t), 2.02, 1.0);
      states[1].velocity = Vec3(1.2 - speed * t > stop ? -speed : 0.0, 0.0, 0.0);
      setpoints[0] = uav.control();
      setpoints[1] = Setpoint{};
      setpoints[1].position = states[1].position;
      filter.filter(states, setpoints, marks);
    }
    uav.step(setpoints[0]);
    smallest = std::min(smallest, uav.state().position.x());
  }
  return smallest;
}

TEST(WallBarrier, AFlownVehiclePinnedByANeighbourStaysInTheDomain) {
  for (const double speed : {0.6, 1.0}) {
    const double with = pinned_flight_smallest_x(true, speed), without = pinned_flight_smallest_x(false, speed);
    EXPECT_GT(with, 0.0) << "neighbour at " << speed << " m/s";
    EXPECT_LT(without, 0.0) << "neighbour at " << speed << " m/s";
    std::printf("[ pinned, flown ] neighbour at %.1f m/s: smallest x %.4f m with the walls, %.4f m without\n", speed,
                with, without);
  }
}


// Random crowds of one to three neighbours (passive or not, within 0.1 to 0.55 m, closing in at up to 1 m/s)
// around a vehicle within 0.2 m of the domain's sides or of a box: every wall's condition holds, the walls'
// own (the domain's sides and the box as a whole, d/dt dist = n . v with n from the box's nearest point).
// Where the neighbours' constraints and the walls' cannot all hold, this is the walls winning.
double worst_wall_slack(const AvoidanceConfig& config, const std::vector<Box>& boxes, double c, const Vec3& p,
                        const Vec3& v) {
  const double g = config.wall_gain;
  double worst = std::min({v.x() + g * (p.x() - c), -v.x() + g * (6.0 - p.x() - c), v.y() + g * (p.y() - c),
                           -v.y() + g * (4.0 - p.y() - c)});
  for (const Box& b : boxes) {
    const Vec3 q(std::clamp(p.x(), b.min.x(), b.max.x()), std::clamp(p.y(), b.min.y(), b.max.y()), p.z());
    const double d = (p - q).norm();
    worst = std::min(worst, (p - q).dot(v) / d + g * (d - c));
  }
  return worst;
}

TEST(WallBarrier, RandomCrowdsPressingAVehicleAgainstTheWallsKeepEveryWall) {
  const Grid grid(2, {0, 0, 0}, {6, 4, 0}, {12, 8, 1});
  const std::vector<Box> boxes{Box{Vec3(2.0, 1.5, 0), Vec3(2.6, 2.3, 0)}};
  AvoidanceConfig config;
  const auto space = std::make_shared<const FreeSpace>(grid, boxes, config.wall_clearance);
  const BruteWalls brute(grid, boxes);
  const double c = space->clearance();
  SafetyFilter walled(config, space), open(config);
  int checked = 0, capped_inside = 0, broken_without = 0;
  double worst_capped = 0.0;
  for (std::uint64_t seed = 1; seed <= 4000; ++seed) {
    Rng rng(seed);
    Vec3 p;
    do {
      p = Vec3(rng.uniform(0, 6), rng.uniform(0, 4), 1.0);
    } while (brute.in_solid(p) || brute.distance(p) > 0.2);
    const std::size_t n = 2 + rng.below(3);
    std::vector<VehicleState> states(n);
    std::vector<Setpoint> setpoints(n);
    std::vector<std::uint8_t> marks(n, 0);
    states[0].position = p;
    setpoints[0].position = p + Vec3(rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), 0.0);
    setpoints[0].velocity = Vec3(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), 0.0);
    for (std::size_t j = 1; j < n; ++j) {
      const double a = rng.uniform(0, 2 * std::numbers::pi), r = rng.uniform(0.1, 0.55);
      states[j].position = p + r * Vec3(std::cos(a), std::sin(a), 0.0);
      states[j].velocity = rng.uniform(0.0, 1.0) * (p - states[j].position).normalized();
      setpoints[j].position = states[j].position;
      setpoints[j].velocity = states[j].velocity;
      marks[j] = rng.uniform() < 0.5;
    }
    std::vector<Setpoint> with = setpoints, without = setpoints;
    walled.filter(states, with, marks);
    open.filter(states, without, marks);
    const Vec3 v = with[0].velocity + config.position_gain * (with[0].position - p);
    const double worst = worst_wall_slack(config, boxes, c, p, v);
    if (brute.distance(p) < c && v.norm() > config.max_speed - 1e-9) {
      // The cap's case (see above): scaled towards zero, the command still moves away from every wall it is
      // inside the clearance of, and keeps the others' condition, so that the slack is at least -gamma_w c.
      EXPECT_GE(worst, -config.wall_gain * c - 1e-7) << "seed " << seed << " at " << p.transpose();
      worst_capped = std::min(worst_capped, worst);
      ++capped_inside;
    } else {
      EXPECT_GE(worst, -1e-7) << "seed " << seed << " at " << p.transpose() << ": command (" << v.transpose() << ")";
    }
    const Vec3 v_open = without[0].velocity + config.position_gain * (without[0].position - p);
    broken_without += worst_wall_slack(config, boxes, c, p, v_open) < -1e-3;
    ++checked;
  }
  EXPECT_GT(broken_without, checked / 4);  // the negative control
  std::printf("[ random pinned ] %d commands keep every wall (%d inside the clearance and capped at max_speed: "
              "short of the bound by %.4f m/s at most); without the walls %d break a wall's condition\n",
              checked, capped_inside, -worst_capped, broken_without);
}
}  // namespace
}  // namespace ef::avoidance
