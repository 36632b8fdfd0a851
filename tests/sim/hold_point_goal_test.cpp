// A goal with a point to hold at (Goal::hover, dispatch/hover_point.hpp): the Individual System plans its
// path to that point, and judges its arrival by the slot (Goal::position), as cli.md defines it. A planner
// that records what it was asked for is the reference.
#include <gtest/gtest.h>

#include <vector>

#include "core/messages.hpp"
#include "core/scenario.hpp"
#include "individual/individual_system.hpp"
#include "individual/planning/path_planner.hpp"

namespace ef {
namespace {

struct StraightPlanner final : planning::PathPlanner {
  std::vector<Vec3> asked;
  std::vector<Vec3> plan(const Vec3& from, const Vec3& goal) override {
    asked.push_back(goal);
    return {from, goal};
  }
};

TEST(HoldPointGoal, ThePathEndsWhereTheUavHoldsAndTheArrivalIsJudgedByTheSlot) {
  VehicleConfig vehicle;
  vehicle.arrival_radius = 0.1;
  const Vec3 start(2, 2, 1);
  individual::IndividualSystem uav(0, "a", individual::individual_config(vehicle), start);
  StraightPlanner planner;
  const Vec3 slot = start + Vec3(0.08, 0, 0), hold = start + Vec3(0.15, 0, 0);
  ASSERT_TRUE(uav.set_goal(Goal{0, slot, Goal::Kind::event, 7, hold}, planner));
  ASSERT_EQ(planner.asked.size(), 1u);
  EXPECT_EQ(planner.asked[0], hold);
  ASSERT_TRUE(uav.path_end().has_value());
  EXPECT_EQ(*uav.path_end(), hold);
  // At the start: 0.08 m from the slot (inside the arrival radius), 0.15 m from where it holds.
  const auto arrival = uav.arrival();
  ASSERT_TRUE(arrival.has_value());
  EXPECT_EQ(arrival->event, 7);
  // Without a point to hold at, the path ends on the slot; a slot 0.12 m away is not arrived at.
  ASSERT_TRUE(uav.set_goal(Goal{0, start + Vec3(0.12, 0, 0), Goal::Kind::event, 8, std::nullopt}, planner));
  EXPECT_EQ(planner.asked.back(), start + Vec3(0.12, 0, 0));
  EXPECT_FALSE(uav.arrival().has_value());
}

}  // namespace
}  // namespace ef
