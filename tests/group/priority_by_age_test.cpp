// Priority by age (src/group/dispatch/priority_by_age.hpp) against the rule written out again here: the
// events crowding a stalled one are those with a slot closer to its centre than its farthest slot plus 3.5
// spacings; of them and the stalled event, the oldest by (time, id) keeps its place and the others give
// way. Closed cases at the reach's edge and for equal times, then random sets against a sort by (time, id).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <tuple>
#include <vector>

#include "core/rng.hpp"
#include "group/dispatch/priority_by_age.hpp"

using namespace ef;
using namespace ef::dispatch;

namespace {

constexpr double kSpacing = 0.53;

EventClaims event(int id, double time, Vec3 centre, std::vector<Vec3> slots) {
  return EventClaims{id, time, centre, std::move(slots)};
}

}  // namespace

TEST(PriorityByAge, TheYoungerGivesWayToTheOlderWithinReach) {
  // The stalled event's farthest slot is 0.4 m out, so its reach is 0.4 + 3.5 x 0.53 = 2.255 m.
  const EventClaims stalled = event(5, 10.0, Vec3(0, 0, 1), {Vec3(0.4, 0, 1), Vec3(-0.2, 0, 1)});
  const double reach = 0.4 + 3.5 * kSpacing;
  const EventClaims older_near = event(2, 9.0, Vec3(3, 0, 1), {Vec3(reach - 1e-9, 0, 1)});
  const EventClaims older_far = event(1, 8.0, Vec3(3, 0, 1), {Vec3(0, reach + 1e-9, 1)});
  const EventClaims younger_near = event(7, 11.0, Vec3(1, 1, 1), {Vec3(1, 1, 1)});

  EXPECT_EQ(crowding(stalled, {older_near, older_far, younger_near}, kSpacing), (std::vector<int>{2, 7}));
  // An older event crowds it: it gives way to that one, and no one else moves.
  GiveWay g = give_way(stalled, {older_near, older_far, younger_near}, kSpacing);
  EXPECT_EQ(g.self_to, 2);
  EXPECT_TRUE(g.others.empty());
  // Only younger ones crowd it: they give way to it.
  g = give_way(stalled, {older_far, younger_near}, kSpacing);
  EXPECT_EQ(g.self_to, -1);
  EXPECT_EQ(g.others, std::vector<int>{7});
  // Nothing within reach: nothing happens.
  g = give_way(stalled, {older_far}, kSpacing);
  EXPECT_EQ(g.self_to, -1);
  EXPECT_TRUE(g.others.empty());
  // The same time: the lower id is the older.
  const EventClaims twin_lower = event(4, 10.0, Vec3(0.5, 0, 1), {Vec3(0.5, 0.5, 1)});
  const EventClaims twin_higher = event(6, 10.0, Vec3(0.5, 0, 1), {Vec3(0.5, 0.5, 1)});
  EXPECT_EQ(give_way(stalled, {twin_lower}, kSpacing).self_to, 4);
  EXPECT_EQ(give_way(stalled, {twin_higher}, kSpacing).others, std::vector<int>{6});
  // Of several older ones, the oldest; the height of a slot does not count.
  const EventClaims oldest_high = event(0, 3.0, Vec3(0, 1, 3), {Vec3(0, 1, 3)});
  EXPECT_EQ(give_way(stalled, {older_near, oldest_high, younger_near}, kSpacing).self_to, 0);
}

TEST(PriorityByAge, RandomSetsFollowTheOrderByTimeThenId) {
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    Rng rng(seed);
    auto draw = [&](int id) {
      EventClaims e;
      e.id = id;
      e.time = std::floor(rng.uniform(0, 6));  // whole seconds: equal times are common
      e.position = Vec3(rng.uniform(0, 8), rng.uniform(0, 8), 1);
      const int m = 1 + static_cast<int>(rng.below(4));
      for (int k = 0; k < m; ++k) e.slots.push_back(e.position + Vec3(rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6), 0));
      return e;
    };
    const EventClaims stalled = draw(0);
    std::vector<EventClaims> others;
    const int n = static_cast<int>(rng.below(8));
    for (int k = 1; k <= n; ++k) others.push_back(draw(k));
    std::shuffle(others.begin(), others.end(), std::mt19937(static_cast<unsigned>(seed)));

    // The rule again: distances by hand, the order by a sort of (time, id).
    double far = 0.0;
    for (const Vec3& s : stalled.slots) far = std::max(far, std::hypot(s.x() - stalled.position.x(), s.y() - stalled.position.y()));
    std::vector<int> near;
    std::vector<std::tuple<double, int>> ranked{{stalled.time, stalled.id}};
    for (const auto& o : others) {
      bool in = false;
      for (const Vec3& s : o.slots) in = in || std::hypot(s.x() - stalled.position.x(), s.y() - stalled.position.y()) < far + 3.5 * kSpacing;
      if (!in) continue;
      near.push_back(o.id);
      ranked.emplace_back(o.time, o.id);
    }
    std::sort(ranked.begin(), ranked.end());
    const int first = std::get<1>(ranked.front());

    const GiveWay g = give_way(stalled, others, kSpacing);
    if (first != stalled.id) {
      EXPECT_EQ(g.self_to, first) << "seed " << seed;
      EXPECT_TRUE(g.others.empty()) << "seed " << seed;
    } else {
      EXPECT_EQ(g.self_to, -1) << "seed " << seed;
      EXPECT_EQ(g.others, near) << "seed " << seed;
    }
  }
}
