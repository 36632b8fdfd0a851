// The barrier's neighbour credit and its vertical share (barrier.cpp, docs/avoidance.md "The neighbour's
// credit"), each against the closed form of the pair's condition on two vehicles.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "barrier_only.hpp"
#include "individual/avoidance/neighbourhood.hpp"
#include "individual/avoidance/safety_filter.hpp"

namespace ef::avoidance {
namespace {

using testing::barrier_only;

// The velocity vehicle 0's position loop will command after the filter.
Vec3 command_of(const AvoidanceConfig& c, const std::vector<VehicleState>& states, const std::vector<Setpoint>& sp) {
  return commanded_velocity(c, states[0], sp[0]);
}

// Vehicle 0 at rest wants 1 m/s straight at vehicle 1, which is `h` beyond the safety distance ahead (+x)
// and moving away at 0.6 m/s (measured), its reference that motion.
struct Following {
  std::vector<VehicleState> states = std::vector<VehicleState>(2);
  std::vector<Setpoint> wanted = std::vector<Setpoint>(2);
};
Following following(const AvoidanceConfig& config, double h) {
  Following f;
  f.states[0].position = Vec3(0.0, 0.0, 1.0);
  f.states[1].position = Vec3(config.safety_distance() + h, 0.0, 1.0);
  f.states[1].velocity = Vec3(0.6, 0.0, 0.0);
  f.wanted[0].position = f.states[0].position;
  f.wanted[0].velocity = Vec3(1.0, 0.0, 0.0);
  f.wanted[1].position = f.states[1].position;
  f.wanted[1].velocity = f.states[1].velocity;
  return f;
}

// Vehicle 0 follows vehicle 1, which is moving away from it along +x at 0.6 m/s (measured). The credit is
// what vehicle 1 commands now: told to stop, it gives none, and vehicle 0 closes at no more than
// gamma h / 2, whatever its measured motion; still commanded away, it lets vehicle 0 follow at its speed.
TEST(BarrierCredit, IsTheNeighboursCommandedMotionNotItsMeasuredOne) {
  const AvoidanceConfig config = barrier_only();
  const double gamma = config.barrier_gain, h = 0.2;
  const Following f = following(config, h);
  const auto closing = [&](const std::vector<Vec3>& commands) {
    std::vector<Setpoint> sp = f.wanted;
    SafetyFilter(config).filter(f.states, sp, {}, {}, commands);
    return command_of(config, f.states, sp).x();  // vehicle 0's speed towards vehicle 1
  };
  // Told to stop (its command 0 while it still moves away): no credit.
  EXPECT_LE(closing({Vec3::Zero(), Vec3::Zero()}), 0.5 * gamma * h + 1e-9);
  EXPECT_GE(closing({Vec3::Zero(), Vec3::Zero()}), 0.5 * gamma * h - 1e-9);
  // Still commanded away at 0.6 m/s: the credit in full.
  EXPECT_NEAR(closing({Vec3::Zero(), Vec3(0.6, 0.0, 0.0)}), 0.5 * gamma * h + 0.6, 1e-9);
  // No commands: the measured velocity stands in.
  EXPECT_NEAR(closing({}), 0.5 * gamma * h + 0.6, 1e-9);
  // Commanded towards vehicle 0: no credit (never a debit: that is vehicle 1's half).
  EXPECT_NEAR(closing({Vec3::Zero(), Vec3(-0.4, 0.0, 0.0)}), 0.5 * gamma * h, 1e-9);
}

// Inside the safety distance the credit fades out, linearly to none at the separation.
TEST(BarrierCredit, FadesOutInsideTheSafetyDistance) {
  const AvoidanceConfig config = barrier_only();
  const double gamma = config.barrier_gain;
  for (const double inside : {0.0, 0.25, 0.5, 1.0, 1.5}) {  // how far inside, in margins
    const double h = -inside * config.margin;
    const Following f = following(config, h);
    std::vector<Setpoint> sp = f.wanted;
    SafetyFilter(config).filter(f.states, sp);
    const double share = std::max(0.0, 1.0 - inside);
    EXPECT_NEAR(command_of(config, f.states, sp).x(), 0.5 * gamma * h + 0.6 * share, 1e-9) << inside << " margins inside";
  }
}

// The credit is judged `credit_lag` ahead at the pair's measured closing speed: vehicle 1 commanded away
// at 0.6 m/s while the pair still closes (its command not flown yet) gives less credit, and none once the
// distance so judged is a margin inside the safety distance. Closed form:
// closing <= gamma h / 2 + 0.6 clamp(1 + (h - lag c) / margin, 0, 1), c the measured closing speed.
TEST(BarrierCredit, IsWithdrawnWhileThePairClosesFasterThanTheCommandsSay) {
  const AvoidanceConfig config = barrier_only();
  const double gamma = config.barrier_gain, h = 0.01;
  for (const double measured : {0.0, 0.05, 0.1, 0.2, 0.4}) {  // vehicle 1's measured speed towards vehicle 0
    Following f = following(config, h);
    f.states[1].velocity = Vec3(-measured, 0.0, 0.0);
    std::vector<Setpoint> sp = f.wanted;
    SafetyFilter(config).filter(f.states, sp, {}, {}, std::vector<Vec3>{Vec3::Zero(), Vec3(0.6, 0.0, 0.0)});
    const double share = std::clamp(1.0 + (h - config.credit_lag * measured) / config.margin, 0.0, 1.0);
    EXPECT_NEAR(command_of(config, f.states, sp).x(), 0.5 * gamma * h + 0.6 * share, 1e-9) << measured << " m/s";
    if (measured >= 0.2) {
      EXPECT_NEAR(command_of(config, f.states, sp).x(), 0.5 * gamma * h, 1e-9) << "no credit";
    }
  }
}

// Against a neighbour that holds still (commanded and measured speed under 0.05 m/s), vehicle 0 answers for
// all of dh/dt >= -gamma h: it may close at gamma h, not gamma h / 2. A neighbour that moves, or one stacked
// above or below, keeps the shared condition.
TEST(BarrierCredit, AHoldingNeighbourLeavesTheWholeConditionToTheMover) {
  const AvoidanceConfig config = barrier_only();
  const double gamma = config.barrier_gain, h = 0.2;
  const auto closing = [&](const Vec3& measured, const Vec3& commanded, double dz = 0.0) {
    Following f = following(config, h);
    f.states[1].velocity = measured;
    f.states[1].position.z() += dz;
    f.wanted[1].velocity = measured;
    std::vector<Setpoint> sp = f.wanted;
    SafetyFilter(config).filter(f.states, sp, {}, {}, std::vector<Vec3>{Vec3::Zero(), commanded});
    const Vec3 n = (f.states[1].position - f.states[0].position).normalized();
    return n.dot(command_of(config, f.states, sp));  // vehicle 0's speed towards vehicle 1
  };
  EXPECT_NEAR(closing(Vec3::Zero(), Vec3::Zero()), gamma * h, 1e-9);
  EXPECT_NEAR(closing(Vec3(0.0, 0.03, 0.0), Vec3(0.0, 0.0, 0.02)), gamma * h, 1e-9);  // drifting a little
  // Commanded to move (sideways, so no credit) or still moving: the shared condition.
  EXPECT_NEAR(closing(Vec3::Zero(), Vec3(0.0, 0.3, 0.0)), 0.5 * gamma * h, 1e-9);
  EXPECT_NEAR(closing(Vec3(0.0, 0.3, 0.0), Vec3::Zero()), 0.5 * gamma * h, 1e-9);
  // Stacked: vehicle 1 0.5 m lower, the pair's direction steeper than 0.3 in z: the shared condition.
  const double dz = -0.5, d = std::hypot(config.safety_distance() + h, dz);
  EXPECT_LE(closing(Vec3::Zero(), Vec3::Zero(), dz), 0.5 * gamma * (d - config.safety_distance()) + 1e-9);
}

// Vehicle 0 sinks back to its altitude onto vehicle 1, which is below it and to one side. The pair's
// condition alone lets it keep sinking at 0.37 m/s by swerving sideways, a swerve the vehicle cannot fly
// before it has tilted; the vertical share holds the descent to 0.3 m/s while it has not begun.
TEST(BarrierVerticalShare, HoldsAStackedDescentUntilTheSwerveIsFlown) {
  const AvoidanceConfig config = barrier_only();
  const double gamma = config.barrier_gain;
  std::vector<VehicleState> states(2);
  states[0].position = Vec3(0.0, 0.0, 1.4);
  states[1].position = Vec3(0.35, 0.0, 0.9);
  const Vec3 away = (states[0].position - states[1].position).normalized();
  const double h = (states[0].position - states[1].position).norm() - config.safety_distance();
  ASSERT_GT(h, 0.0);
  ASSERT_GT(away.z(), 0.3);  // stacked
  std::vector<Setpoint> wanted(2);
  wanted[0].position = states[0].position;
  wanted[0].velocity = Vec3(0.0, 0.0, -1.0);
  wanted[1].position = states[1].position;
  const auto descent = [&](const Vec3& measured) {
    std::vector<VehicleState> s = states;
    s[0].velocity = measured;
    std::vector<Setpoint> sp = wanted;
    SafetyFilter(config).filter(s, sp);
    const Vec3 v = commanded_velocity(config, s[0], sp[0]);
    EXPECT_GE(away.dot(v), -0.5 * gamma * h - 1e-9);  // the pair's condition holds as well
    return v.z();
  };
  // The plain projection onto the pair's half-space, by hand: how fast it would let vehicle 0 sink.
  const Vec3 d = wanted[0].velocity;
  const Vec3 plain = d + (-0.5 * gamma * h - away.dot(d)) * away;
  ASSERT_LT(plain.z(), -0.35);
  // Not moving sideways yet: the descent is held to the slow vertical approach.
  EXPECT_NEAR(descent(Vec3::Zero()), -0.3, 1e-9);
  // Already swerving away at 0.5 m/s: the measured motion pays for the descent, up to the plain answer.
  EXPECT_LT(descent(Vec3(-0.5, 0.0, 0.0)), -0.3 - 0.05);
  // Moving towards vehicle 1 horizontally: the slow approach fades out with the closing speed, gone at
  // 0.1 m/s: no vertical approach then (no escape is asked either).
  for (const double towards : {0.05, 0.1, 0.3}) {
    const double horizontal = away.x() * towards;  // away.x() < 0: closing
    const double exact = (-0.5 * gamma * h - horizontal) / away.z();
    const double slow = 0.3 * std::clamp(1.0 + horizontal / 0.1, 0.0, 1.0);
    EXPECT_NEAR(descent(Vec3(towards, 0.0, 0.0)), std::min(-slow, exact) < plain.z() ? plain.z() : std::min(-slow, exact),
                1e-9) << towards << " m/s towards";
  }
  EXPECT_NEAR(descent(Vec3(0.3, 0.0, 0.0)), 0.0, 1e-9);  // held level
  // A pair side by side (not stacked) gets no vertical share: the plain projection (vehicle 1 holds still,
  // so vehicle 0 answers for all of the condition).
  std::vector<VehicleState> level = states;
  level[1].position = Vec3(0.6, 0.0, 1.4);
  std::vector<Setpoint> sp = wanted;
  sp[0].velocity = Vec3(1.0, 0.0, 0.0);
  SafetyFilter(config).filter(level, sp);
  const double hl = 0.6 - config.safety_distance();
  EXPECT_NEAR(commanded_velocity(config, level[0], sp[0]).x(), gamma * hl, 1e-9);
}

}  // namespace
}  // namespace ef::avoidance
