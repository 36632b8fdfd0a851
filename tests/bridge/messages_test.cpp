// The bridge's messages (src/bridge/messages.hpp) carry the blocks' values unchanged, and a malformed
// message is refused with a BridgeError instead of reaching a block.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "bridge/messages.hpp"

using namespace ef;

namespace {
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(const Vec3& a, const Vec3& b) {
  return same_bits(a.x(), b.x()) && same_bits(a.y(), b.y()) && same_bits(a.z(), b.z());
}
}  // namespace

TEST(BridgeMessages, ATickCarriesEveryKindOfCommandUnchanged) {
  std::vector<sim::VehicleCommand> commands;
  Goal g{2, Vec3(1.0 / 3.0, 2.5e-7, 1.0), Goal::Kind::event, 7, Vec3(0.1, 0.2, 1.0)};
  commands.push_back({sim::VehicleCommand::Kind::goal, 2, g, 0.0, 0, true});
  commands.push_back({sim::VehicleCommand::Kind::land, 1, Goal{}, 0.0, 0, true});
  commands.push_back({sim::VehicleCommand::Kind::restart, 2, Goal{}, 1.2345678901234567, 0, true});
  commands.push_back({sim::VehicleCommand::Kind::link, 0, Goal{}, 0.0, 0, false});
  commands.push_back({sim::VehicleCommand::Kind::rotor, 2, Goal{}, 0.625, 3, true});
  const bridge::TickOut tick(42, 1, 0.01 * 17, commands, {1, 0, 1});
  const auto mine = bridge::commands_of(tick.msg, 2, 3);
  ASSERT_EQ(mine.size(), 3u);
  EXPECT_EQ(mine[0].kind, sim::VehicleCommand::Kind::goal);
  EXPECT_TRUE(same_bits(mine[0].goal.position, g.position));
  ASSERT_TRUE(mine[0].goal.hover.has_value());
  EXPECT_TRUE(same_bits(*mine[0].goal.hover, *g.hover));
  EXPECT_EQ(mine[0].goal.event, 7);
  EXPECT_EQ(mine[0].goal.vehicle, 2);
  EXPECT_TRUE(same_bits(mine[1].value, 1.2345678901234567));
  EXPECT_EQ(mine[2].rotor, 3);
  EXPECT_EQ(bridge::commands_of(tick.msg, -1, 3).size(), 5u);
  EXPECT_FALSE(bridge::commands_of(tick.msg, 0, 3)[0].up);
  EXPECT_EQ(tick.msg.revision, 1u);
  EXPECT_TRUE(bridge::is_member(tick.msg, 0));
  EXPECT_FALSE(bridge::is_member(tick.msg, 1));
  EXPECT_TRUE(bridge::is_member(tick.msg, 2));
  EXPECT_EQ(bridge::member_count(tick.msg), 2u);
}

TEST(BridgeMessages, AReportCarriesAPeriodsAccountUnchanged) {
  sim::PeriodAccount a;
  sim::GoalOutcome o;
  o.goal = Goal{1, Vec3(3.0, 4.0, 1.0), Goal::Kind::event, 5, std::nullopt};
  o.planned = true;
  o.from = Vec3(0.1, 0.7, 1.0);
  o.path = {o.from, Vec3(1.0 / 7.0, 2.0, 1.0), o.goal.position};
  a.goals.push_back(o);
  a.flying = true;
  a.changed = true;
  a.arrival = Arrival{1, 5, 0.0, Vec3(2.9999999999, 4.0000001, 1.0)};
  for (int k = 0; k < 10; ++k) a.steps.push_back(Vec3(k * 0.1, std::sqrt(2.0) * k, 1.0 + 1e-9 * k));
  a.status.state.position = Vec3(M_PI, M_E, 1.0);
  a.status.state.velocity = Vec3(-0.3, 0.4, 1e-300);
  a.status.state.attitude = Eigen::AngleAxisd(0.3, Vec3(0.0, 0.6, 0.8)).toRotationMatrix();
  a.status.state.body_rates = Vec3(0.01, -0.02, 0.03);
  a.status.state.time = 12.34;
  a.status.landing_or_landed = true;
  a.status.verdict = control::SupervisorVerdict::landing;
  a.status.has_goal = true;
  a.status.goal = o.goal;
  a.status.distance_to_goal = 1.0 / 9.0;
  a.status.planning_failures = 2;
  a.status.path = {Vec3(5.0, 6.0, 1.0)};
  const bridge::ReportOut out(9, 1, a);
  const sim::PeriodAccount b = bridge::account_of(out.msg);
  ASSERT_EQ(b.goals.size(), 1u);
  EXPECT_TRUE(b.goals[0].planned);
  EXPECT_TRUE(same_bits(b.goals[0].from, o.from));
  ASSERT_EQ(b.goals[0].path.size(), 3u);
  EXPECT_TRUE(same_bits(b.goals[0].path[1], o.path[1]));
  ASSERT_TRUE(b.arrival.has_value());
  EXPECT_EQ(b.arrival->event, 5);
  EXPECT_TRUE(same_bits(b.arrival->position, a.arrival->position));
  ASSERT_EQ(b.steps.size(), 10u);
  for (int k = 0; k < 10; ++k) EXPECT_TRUE(same_bits(b.steps[k], a.steps[k])) << k;
  EXPECT_TRUE(same_bits(b.status.state.position, a.status.state.position));
  EXPECT_TRUE(same_bits(b.status.state.velocity, a.status.state.velocity));
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_TRUE(same_bits(b.status.state.attitude(r, c), a.status.state.attitude(r, c)));
  EXPECT_TRUE(same_bits(b.status.state.time, 12.34));
  EXPECT_EQ(b.status.verdict, control::SupervisorVerdict::landing);
  EXPECT_TRUE(b.status.landing_or_landed);
  EXPECT_EQ(b.status.planning_failures, 2);
  EXPECT_TRUE(same_bits(b.status.distance_to_goal, 1.0 / 9.0));
  EXPECT_EQ(b.status.goal.event, 5);
}

TEST(BridgeMessages, ANeighbourMessageCarriesWhatTheAvoidanceReads) {
  avoidance::NeighbourMessage m;
  m.id = 3;
  m.state.position = Vec3(1.0 / 3.0, 2.0, 1.0);
  m.state.velocity = Vec3(0.5, -0.25, 0.0);
  m.reference.position = Vec3(0.4, 2.1, 1.0);
  m.reference.velocity = Vec3(1.0, 0.0, 0.0);
  m.reference.acceleration = Vec3(0.0, 0.1, 0.0);
  m.reference.yaw = 0.7;
  m.passive = true;
  m.command = Vec3(0.9, 0.1, 0.0);
  const auto msg = bridge::neighbour_msg(11, 3, m);
  EXPECT_TRUE(msg.flying);
  const auto back = bridge::neighbour_of(msg);
  EXPECT_EQ(back.id, 3);
  EXPECT_TRUE(same_bits(back.state.position, m.state.position));
  EXPECT_TRUE(same_bits(back.reference.acceleration, m.reference.acceleration));
  EXPECT_TRUE(back.passive);
  ASSERT_TRUE(back.command.has_value());
  EXPECT_TRUE(same_bits(*back.command, *m.command));
  EXPECT_FALSE(bridge::neighbour_msg(11, 4, std::nullopt).flying);
}

TEST(BridgeMessages, MalformedMessagesAreRefused) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  {
    const bridge::TickOut tick(1, 0, 0.0, {{sim::VehicleCommand::Kind::land, 5, Goal{}, 0.0, 0, true}}, {1, 1, 1});
    EXPECT_THROW(bridge::commands_of(tick.msg, -1, 3), bridge::BridgeError);  // no vehicle 5 of 3
  }
  {
    const bridge::TickOut tick(1, 0, 0.0, {{sim::VehicleCommand::Kind::rotor, 0, Goal{}, 0.5, 7, true}}, {1, 1, 1});
    EXPECT_THROW(bridge::commands_of(tick.msg, -1, 3), bridge::BridgeError);  // no rotor 7
  }
  {
    Goal g{0, Vec3(nan, 1.0, 1.0), Goal::Kind::coverage, -1, std::nullopt};
    const bridge::TickOut tick(1, 0, 0.0, {{sim::VehicleCommand::Kind::goal, 0, g, 0.0, 0, true}}, {1, 1, 1});
    EXPECT_THROW(bridge::commands_of(tick.msg, -1, 3), bridge::BridgeError);  // NaN goal
  }
  {
    bridge::TickOut tick(1, 0, 0.0, {{sim::VehicleCommand::Kind::land, 0, Goal{}, 0.0, 0, true}}, {1, 1, 1});
    tick.commands[0].kind = 9;
    EXPECT_THROW(bridge::commands_of(tick.msg, -1, 3), bridge::BridgeError);  // no such kind
  }
  {
    avoidance::NeighbourMessage m;
    m.state.position = Vec3(nan, 0.0, 1.0);
    EXPECT_THROW(bridge::neighbour_of(bridge::neighbour_msg(1, 0, m)), bridge::BridgeError);
  }
  {
    sim::PeriodAccount a;
    bridge::ReportOut out(1, 0, a);
    out.msg.status.verdict = 8;
    EXPECT_THROW(bridge::account_of(out.msg), bridge::BridgeError);
  }
}
