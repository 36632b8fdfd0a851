// Safety filter and neighbour search: brute force, the barrier condition itself, and swaps flown by a
// stand-in vehicle with a negative control (avoidance off must collide).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <cstdio>
#include <limits>
#include <numbers>
#include <vector>

#include "core/rng.hpp"
#include "individual/avoidance/neighbour_grid.hpp"
#include "individual/avoidance/safety_filter.hpp"

namespace ef::avoidance {
namespace {

TEST(NeighbourGrid, SameNeighboursAsBruteForce) {
  Rng rng(3);
  std::vector<Vec3> points;
  for (int i = 0; i < 400; ++i) points.emplace_back(rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(0, 2));
  points.push_back(points[10]);  // a coincident pair
  NeighbourGrid grid;
  const double radius = 0.9;
  grid.build(points, radius);
  std::vector<std::size_t> found;
  for (std::size_t i = 0; i < points.size(); ++i) {
    found.clear();
    grid.neighbours(i, radius, found);
    std::vector<std::size_t> brute;
    for (std::size_t j = 0; j < points.size(); ++j)
      if (j != i && (points[j] - points[i]).norm() <= radius) brute.push_back(j);
    EXPECT_EQ(found, brute) << "vehicle " << i;
  }
}

// The barrier condition each filtered command must meet, recomputed here from its definition; and
// vehicles placed far from all others, whose set-points must pass unchanged.
TEST(SafetyFilter, CommandsMeetTheBarrierConditionAndChangeNothingFarAway) {
  AvoidanceConfig config;
  SafetyFilter filter(config);
  const double gamma = config.barrier_gain, safety = config.separation + config.margin;
  // Beyond every interaction range: the barrier's reach at the fastest command here (|v| < 1.5 m/s, so
  // gamma h / 2 exceeds any closing speed), the right-hand rule's, and the passing layer's (references
  // within pass_range + pass_brake_range, each at most 0.15 m from its vehicle).
  const double isolated = std::max({safety + 2.0 * 1.5 / gamma, config.right_hand_range,
                                    config.pass_range + config.pass_brake_range + 0.3}) + 0.1;
  int barrier_checked = 0;  // commands the barrier replaced, checked against max_speed
  int far_checked = 0;      // vehicles beyond every range, checked unchanged
  for (int trial = 0; trial < 50; ++trial) {
    // One seed per trial: a failure names the seed that regenerates its input alone.
    const std::uint64_t seed = 21000 + static_cast<std::uint64_t>(trial);
    SCOPED_TRACE("seed " + std::to_string(seed));
    Rng rng(seed);
    std::vector<VehicleState> states(12);
    std::vector<Setpoint> setpoints(12);
    for (std::size_t i = 0; i < states.size(); ++i) {
      // The first 9 in a crowd, the last 3 far from all others (by construction: 10 m apart, 10 m out).
      if (i >= 9) {
        states[i].position = Vec3(13.0 + 10.0 * static_cast<double>(i - 9), rng.uniform(0, 3), 1.0);
      } else {
        // Rejection-sample starts at least the safety distance apart (the barrier's safe set).
        for (;;) {
          states[i].position = Vec3(rng.uniform(0, 3), rng.uniform(0, 3), 1.0);
          bool ok = true;
          for (std::size_t j = 0; j < i; ++j) ok = ok && (states[j].position - states[i].position).norm() >= safety;
          if (ok) break;
        }
      }
      setpoints[i].position = states[i].position + Vec3(rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), 0.0);
      setpoints[i].velocity = Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), 0.0);
    }
    const auto original = setpoints;
    filter.filter(states, setpoints);
    for (std::size_t i = 0; i < states.size(); ++i) {
      const Vec3 command = setpoints[i].velocity + config.position_gain * (setpoints[i].position - states[i].position);
      EXPECT_TRUE(command.allFinite());
      const bool changed = setpoints[i].position != original[i].position || setpoints[i].velocity != original[i].velocity;
      // A command the barrier replaced (position = the vehicle's own) is capped at max_speed.
      if (changed && setpoints[i].position == states[i].position) {
        EXPECT_LE(command.norm(), config.max_speed + 1e-9) << "trial " << trial << " vehicle " << i;
        ++barrier_checked;
      }
      double nearest = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < states.size(); ++j) {
        if (j == i) continue;
        const Vec3 d = states[i].position - states[j].position;
        nearest = std::min(nearest, d.norm());
        // Nearest 16 only are constrained; with 12 vehicles that is all of them. Every vehicle is at rest, so
        // against a vehicle that wants to move every neighbour holds still: it answers for all of dh/dt.
        const Vec3 wanted = original[i].velocity + config.position_gain * (original[i].position - states[i].position);
        const double share = wanted.norm() > 0.05 ? 1.0 : 0.5;
        EXPECT_GE(d.normalized().dot(command), -share * gamma * (d.norm() - safety) - 1e-6)
            << "trial " << trial << " vehicle " << i << " neighbour " << j;
      }
      // Beyond every interaction range the set-point passes unchanged.
      if (nearest > isolated) {
        EXPECT_EQ(setpoints[i].position, original[i].position) << "trial " << trial << " vehicle " << i;
        EXPECT_EQ(setpoints[i].velocity, original[i].velocity) << "trial " << trial << " vehicle " << i;
        EXPECT_EQ(setpoints[i].acceleration, original[i].acceleration) << "trial " << trial << " vehicle " << i;
        ++far_checked;
      }
    }
  }
  // Both halves ran: commands the barrier replaced, and every isolated vehicle.
  EXPECT_GT(barrier_checked, 50);
  EXPECT_EQ(far_checked, 3 * 50);
  std::printf("[ barrier ] %d replaced commands checked, %d isolated vehicles checked\n", barrier_checked,
              far_checked);
}

// A passive vehicle (landing: it ignores its set-point) descends onto one that holds its position below
// it. Marked passive, the one below answers for the whole closing speed, dh/dt >= -gamma h; unmarked (the
// negative control) it takes only its half and, with the other not doing its share, the pair closes faster
// than the barrier allows. The passive vehicle's own set-point is left as it was.
TEST(SafetyFilter, APassiveNeighbourIsAvoidedAlone) {
  AvoidanceConfig config;
  config.pass_distance = 0.0;  // the barrier alone
  const double gamma = config.barrier_gain, safety = config.separation + config.margin;
  std::vector<VehicleState> states(2);
  states[0].position = Vec3(0.0, 0.0, 1.0);
  states[1].position = Vec3(0.0, 0.0, 1.0 + safety + 0.1);
  states[1].velocity = Vec3(0.0, 0.0, -0.5);  // descending at 0.5 m/s
  const auto closing_rate = [&](const std::vector<Setpoint>& sp) {
    const Vec3 command = sp[0].velocity + config.position_gain * (sp[0].position - states[0].position);
    const Vec3 away = (states[0].position - states[1].position).normalized();
    return away.dot(command - states[1].velocity);  // dh/dt with the passive vehicle's actual motion
  };
  std::vector<Setpoint> hold(2);
  hold[0].position = states[0].position;
  hold[1].position = states[1].position + Vec3(0.3, 0.0, 0.0);  // ignored by the vehicle
  const double h = 0.1;
  {
    std::vector<Setpoint> sp = hold;
    const std::vector<std::uint8_t> passive{0, 1};
    SafetyFilter(config).filter(states, sp, passive);
    EXPECT_GE(closing_rate(sp), -gamma * h - 1e-9);
    EXPECT_EQ(sp[1].position, hold[1].position);
    EXPECT_EQ(sp[1].velocity, hold[1].velocity);
  }
  {
    std::vector<Setpoint> sp = hold;
    SafetyFilter(config).filter(states, sp);
    EXPECT_LT(closing_rate(sp), -gamma * h - 0.1);
  }
}

// A crowd denser than the 16 constraints a vehicle keeps, in 3-D: every command must meet the barrier
// condition against its 16 nearest neighbours (by distance, ties by index), recomputed here by brute
// force, which checks the filter's neighbour selection as well as its projection.
TEST(SafetyFilter, DenseCrowdCommandsMeetTheBarrierConditionAgainstTheSixteenNearest) {
  AvoidanceConfig config;
  SafetyFilter filter(config);
  const double gamma = config.barrier_gain, safety = config.separation + config.margin;
  int selections = 0;  // vehicles with more than 16 others within the filter's reach
  for (int trial = 0; trial < 20; ++trial) {
    // One seed per trial: a failure names the seed that regenerates its input alone.
    const std::uint64_t seed = 5000 + static_cast<std::uint64_t>(trial);
    SCOPED_TRACE("seed " + std::to_string(seed));
    Rng rng(seed);
    std::vector<VehicleState> states;
    std::vector<Setpoint> setpoints;
    while (states.size() < 36) {
      VehicleState s;
      s.position = Vec3(rng.uniform(0, 2.6), rng.uniform(0, 2.6), rng.uniform(0.5, 1.5));
      bool ok = true;
      for (const auto& o : states) ok = ok && (o.position - s.position).norm() >= safety;
      if (!ok) continue;
      s.velocity = Vec3(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-0.2, 0.2));
      Setpoint sp;
      sp.position = s.position;
      sp.velocity = Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-0.3, 0.3));
      states.push_back(s);
      setpoints.push_back(sp);
    }
    const auto original = setpoints;
    filter.filter(states, setpoints);
    for (std::size_t i = 0; i < states.size(); ++i) {
      const Vec3 command = setpoints[i].velocity + config.position_gain * (setpoints[i].position - states[i].position);
      const double wanted = original[i].velocity.norm();
      std::vector<std::pair<double, std::size_t>> others;
      for (std::size_t j = 0; j < states.size(); ++j)
        if (j != i) others.emplace_back((states[j].position - states[i].position).squaredNorm(), j);
      std::sort(others.begin(), others.end());
      selections += others.size() > 16 && others[16].first <= 2.0 * 2.0;
      for (std::size_t k = 0; k < 16; ++k) {
        const std::size_t j = others[k].second;
        const Vec3 d = states[i].position - states[j].position;
        const Vec3 n = d.normalized();
        // A neighbour holding still (under 0.05 m/s, not stacked) leaves all of dh/dt to a vehicle that moves.
        const bool holding = wanted > 0.05 && std::abs(n.z()) <= 0.3 && states[j].velocity.norm() < 0.05;
        const double bound = holding ? -gamma * (d.norm() - safety) + n.dot(states[j].velocity)
                                     : -0.5 * gamma * (d.norm() - safety) + std::min(0.0, n.dot(states[j].velocity));
        EXPECT_GE(n.dot(command), bound - 1e-6) << "trial " << trial << " vehicle " << i << " neighbour " << j;
      }
    }
  }
  EXPECT_GT(selections, 100);  // the selection did run
}

// Stand-in vehicle: PD on the set-point to an acceleration, limited to 3.5 m/s^2 (a 20 degree tilt), with
// a velocity gain that gives the ~0.2 s velocity response of the firmware cascade (anchors.md).
struct StandIn {
  Vec3 position, velocity = Vec3::Zero();
  void step(const Setpoint& sp, double dt) {
    Vec3 a = 10.0 * (sp.position - position) + 5.0 * (sp.velocity - velocity) + sp.acceleration;
    if (a.norm() > 3.5) a *= 3.5 / a.norm();
    velocity += a * dt;
    position += velocity * dt;
  }
};

struct SwapResult {
  double min_separation = std::numeric_limits<double>::infinity();
  int violations = 0;
  double all_arrived = -1.0;  // time when every vehicle was at its goal, -1 if never
};

// A straight-line go-to set-point: on the line to the goal, at full speed until the braking distance.
Setpoint go_to(const Vec3& position, const Vec3& goal, double max_speed) {
  Setpoint sp;
  const Vec3 offset = goal - position;
  const double distance = offset.norm();
  if (distance < 0.05) {
    sp.position = goal;
    return sp;
  }
  sp.position = position;
  sp.velocity = offset / distance * std::min(max_speed, std::sqrt(2.0 * 1.0 * distance));
  return sp;
}

// n vehicles on a circle fly to the antipode, all at once.
SwapResult antipodal_swap(int n, double radius, bool avoidance, double time_limit) {
  AvoidanceConfig config;
  config.position_gain = 10.0 / 5.0;  // k_p / k_v of the stand-in's PD law
  SafetyFilter filter(config);
  std::vector<StandIn> vehicles;
  std::vector<Vec3> goals;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n;
    const Vec3 start(radius * std::cos(a), radius * std::sin(a), 1.0);
    goals.push_back(-start + Vec3(0, 0, 2.0));
    vehicles.push_back({start});
  }
  std::vector<VehicleState> states(n);
  std::vector<Setpoint> setpoints(n);
  SwapResult result;
  const double dt = 0.001;
  for (int k = 0; k * dt < time_limit; ++k) {
    for (int i = 0; i < n; ++i) {
      states[i].time = k * dt;
      states[i].position = vehicles[i].position;
      states[i].velocity = vehicles[i].velocity;
    }
    if (k % 10 == 0) {
      for (int i = 0; i < n; ++i) setpoints[i] = go_to(states[i].position, goals[i], config.max_speed);
      if (avoidance) filter.filter(states, setpoints);
    }
    for (int i = 0; i < n; ++i) vehicles[i].step(setpoints[i], dt);
    bool arrived = true;
    for (int i = 0; i < n; ++i) {
      arrived = arrived && (vehicles[i].position - goals[i]).norm() <= 0.1;
      for (int j = i + 1; j < n; ++j) {
        const double d = (vehicles[i].position - vehicles[j].position).norm();
        result.min_separation = std::min(result.min_separation, d);
        if (d < config.separation) ++result.violations;
      }
    }
    if (arrived && result.all_arrived < 0) {
      result.all_arrived = k * dt;
      break;
    }
  }
  return result;
}

TEST(SafetyFilter, HeadOnSwapCollidesWithoutAvoidance) {
  const SwapResult off = antipodal_swap(2, 1.5, false, 8.0);
  EXPECT_GT(off.violations, 0);
  EXPECT_LT(off.min_separation, 0.1);
}

class AntipodalSwap : public ::testing::TestWithParam<int> {};

TEST_P(AntipodalSwap, KeepsSeparationAndArrivesInTime) {
  const int n = GetParam();
  const double radius = 2.0;
  const double straight_line_time = 2.0 * radius / 1.0;  // at max_speed
  const SwapResult on = antipodal_swap(n, radius, true, 3.0 * straight_line_time);
  RecordProperty("min_separation", std::to_string(on.min_separation));
  EXPECT_EQ(on.violations, 0) << "min separation " << on.min_separation;
  EXPECT_GE(on.min_separation, 0.5);
  EXPECT_GT(on.all_arrived, 0.0) << "not every vehicle reached its goal within 3x the straight-line time";
  std::printf("[ swap n=%d ] min separation %.3f m, all arrived at %.2f s (limit %.1f s)\n", n, on.min_separation,
              on.all_arrived, 3.0 * straight_line_time);
}

// 8 and 16 vehicles still jam in the centre within 3x the straight-line time (docs/avoidance.md).
INSTANTIATE_TEST_SUITE_P(Fleet, AntipodalSwap, ::testing::Values(2, 4));

}  // namespace
}  // namespace ef::avoidance

namespace ef::avoidance {
namespace {

// Two references head-on on the x axis, `gap` apart, each moving towards the other at `speed`.
struct HeadOn {
  std::vector<VehicleState> states{2};
  std::vector<Setpoint> setpoints{2};
  HeadOn(double gap, double speed) {
    for (int i = 0; i < 2; ++i) {
      const double side = i == 0 ? -1.0 : 1.0;
      states[i].position = Vec3(side * gap / 2, 0.0, 1.0);
      setpoints[i].position = states[i].position;
      setpoints[i].velocity = Vec3(-side * speed, 0.0, 0.0);
    }
  }
};

TEST(PassingLayer, HeadOnPairShiftsOppositeWaysByHalfThePassDistanceWithinRange) {
  AvoidanceConfig config;
  config.separation = 0.1;  // keep the barrier out of it (pass parameters are separate): only layer 1 acts
  config.margin = 0.0;
  config.right_hand_angle = 0.0;
  config.unblock_climb_speed = 0.0;
  SafetyFilter filter(config);
  // Full shift inside pass_full_range: each reference moves pass_distance / 2 (capped), to its right.
  HeadOn near(0.5 * config.pass_full_range + 0.3, 0.3);
  near.states[0].position.x() = -0.5 * config.pass_full_range / 2;
  near.states[1].position.x() = 0.5 * config.pass_full_range / 2;
  near.setpoints[0].position = near.states[0].position;
  near.setpoints[1].position = near.states[1].position;
  filter.filter(near.states, near.setpoints);
  const Vec3 a = filter.pass_offset(0), b = filter.pass_offset(1);
  EXPECT_NEAR((a + b).norm(), 0.0, 1e-12);  // reciprocal: opposite shifts
  EXPECT_NEAR(a.norm(), std::min(config.pass_distance / 2, config.max_pass_offset), 1e-9);
  // Vehicle 0 flies +x: its right, seen from above with z up, is -y.
  EXPECT_LT(a.y(), 0.0);
  EXPECT_NEAR(a.x(), 0.0, 1e-9);
  // Beyond pass_range: no shift (and beyond the braking range, nothing changes at all).
  HeadOn far(config.pass_range + 0.01, 0.3);
  filter.filter(far.states, far.setpoints);
  EXPECT_EQ(filter.pass_offset(0), Vec3::Zero());
  HeadOn very_far(config.pass_range + config.pass_brake_range + 0.01, 1.0);
  const auto before = very_far.setpoints;
  filter.filter(very_far.states, very_far.setpoints);
  EXPECT_EQ(very_far.setpoints[0].velocity, before[0].velocity);
  EXPECT_EQ(filter.modified(), 0u);
  // A pair that passes wide of each other (miss distance > pass_distance) is left alone.
  HeadOn wide(0.8, 0.3);
  wide.states[1].position.y() = wide.setpoints[1].position.y() = config.pass_distance + 0.01;
  filter.filter(wide.states, wide.setpoints);
  EXPECT_EQ(filter.pass_offset(0), Vec3::Zero());
}

TEST(PassingLayer, VelocityFeedForwardIsTheRateOfTheShift) {
  // The shifted reference's velocity minus the slowed path velocity must equal d(offset)/dt, checked by
  // a central difference of the offset along the references' own (slowed) motion.
  AvoidanceConfig config;
  config.separation = 0.1;
  config.margin = 0.0;
  config.right_hand_angle = 0.0;
  config.unblock_climb_speed = 0.0;
  SafetyFilter filter(config);
  for (double gap : {0.35, 0.5, 0.75, 0.9}) {
    HeadOn pair(gap, 0.3);  // at pass_speed: no slowing
    pair.setpoints[1].position.y() = pair.states[1].position.y() = 0.1;  // a small miss distance
    filter.filter(pair.states, pair.setpoints);
    const Vec3 rate = pair.setpoints[0].velocity - Vec3(0.3, 0.0, 0.0);
    const double h = 1e-5;
    Vec3 offsets[2];
    for (int k = 0; k < 2; ++k) {
      const double dt = k == 0 ? -h : h;
      HeadOn moved(gap, 0.3);
      moved.setpoints[1].position.y() = moved.states[1].position.y() = 0.1;
      for (int i = 0; i < 2; ++i) {
        moved.setpoints[i].position += moved.setpoints[i].velocity * dt;
        moved.states[i].position = moved.setpoints[i].position;
      }
      filter.filter(moved.states, moved.setpoints);
      offsets[k] = filter.pass_offset(0);
    }
    const Vec3 numeric = (offsets[1] - offsets[0]) / (2 * h);
    EXPECT_LT((rate - numeric).norm(), 1e-5 + 1e-3 * numeric.norm()) << "gap " << gap;
  }
}

}  // namespace
}  // namespace ef::avoidance
