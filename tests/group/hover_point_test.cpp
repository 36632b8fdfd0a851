// Where a UAV holds at its slot (dispatch/hover_point.hpp), against the rule written out with plain
// distances: on an open ring every UAV holds `offset` outwards, so the ring's chord grows by the closed form
// separation (R + offset) / R; by a wall or a foreign claim the move shrinks or vanishes; random crowds of
// claims never see a holding point come nearer than its slot unless it stays `keep` away.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "core/free_space.hpp"
#include "core/grid.hpp"
#include "core/rng.hpp"
#include "group/dispatch/hover_point.hpp"
#include "group/dispatch/slots.hpp"

using namespace ef;
using namespace ef::dispatch;

namespace {

constexpr double kSeparation = 0.5;
constexpr double kOffset = 0.05;
constexpr double kKeep = 0.58;  // the slots' spacing (0.53) + the offset

FreeSpace open_space(double clearance = 0.05) {
  static const Grid grid(2, {0, 0, 0}, {10, 10, 0}, {20, 20, 1});
  return FreeSpace(grid, {}, clearance);
}

}  // namespace

TEST(HoverPoint, AnOpenRingHoldsOutwardsAndItsChordGrowsByTheClosedForm) {
  const FreeSpace space = open_space();
  const Vec3 centre(5, 5, 0);
  for (int m = 2; m <= 8; ++m) {
    const auto slots = event_slots(centre, m, kSeparation, 0.3);
    const double r = slot_radius(m, kSeparation);
    std::vector<Vec3> held;
    for (const Vec3& s : slots) held.push_back(hover_point(space, centre, s, slots, kOffset, kKeep, 0.05));
    for (std::size_t k = 0; k < slots.size(); ++k) {
      EXPECT_NEAR((held[k] - slots[k]).norm(), kOffset, 1e-12) << "m = " << m;
      EXPECT_NEAR((held[k] - centre).norm(), r + kOffset, 1e-12) << "m = " << m;
      EXPECT_NEAR((held[k] - held[(k + 1) % slots.size()]).norm(), kSeparation * (r + kOffset) / r, 1e-12)
          << "m = " << m;
    }
  }
}

TEST(HoverPoint, ALoneUavHoldsOnItsEvent) {
  const Vec3 c(5, 5, 0);
  EXPECT_EQ(hover_point(open_space(), c, c, {}, kOffset, kKeep, 0.05), c);
}

TEST(HoverPoint, AWallTakesHalfTheMoveOrAll) {
  const FreeSpace space = open_space(0.05);
  // A slot 0.2 m from the domain's side x = 10, the event inside: outwards is towards the wall.
  const Vec3 c(9.5, 5, 0);
  // Room for the whole move: the point 0.05 further out still keeps the 0.05 clearance.
  EXPECT_NEAR(hover_point(space, c, Vec3(9.8, 5, 0), {}, kOffset, kKeep, 0.05)[0], 9.85, 1e-12);
  // Room for half of it: 9.94 + 0.05 is inside the clearance, 9.94 + 0.025 is not.
  EXPECT_NEAR(hover_point(space, Vec3(9.64, 5, 0), Vec3(9.92, 5, 0), {}, kOffset, kKeep, 0.05)[0], 9.945, 1e-12);
  // None: the slot is on the clearance line.
  EXPECT_EQ(hover_point(space, Vec3(9.65, 5, 0), Vec3(9.95, 5, 0), {}, kOffset, kKeep, 0.05), Vec3(9.95, 5, 0));
}

TEST(HoverPoint, AForeignClaimOutsideIsNeverApproached) {
  const FreeSpace space = open_space();
  const Vec3 c(5, 5, 0), slot(5.25, 5, 0);
  // A claim straight outwards, 0.53 m from the slot: every move outwards comes nearer, and not `keep` away.
  EXPECT_EQ(hover_point(space, c, slot, {Vec3(5.78, 5, 0)}, kOffset, kKeep, 0.05), slot);
  // 0.605 m away: the half move stays 0.58 away, the whole does not.
  EXPECT_NEAR(hover_point(space, c, slot, {Vec3(5.855, 5, 0)}, kOffset, kKeep, 0.05)[0], 5.275, 1e-12);
  // Far enough for the whole move.
  EXPECT_NEAR(hover_point(space, c, slot, {Vec3(5.95, 5, 0)}, kOffset, kKeep, 0.05)[0], 5.30, 1e-12);
}

TEST(HoverPoint, RandomCrowdsKeepTheRule) {
  const FreeSpace space = open_space();
  Rng rng(20261222);
  int moved = 0, kept = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Vec3 c(rng.uniform(0.5, 9.5), rng.uniform(0.5, 9.5), 0);
    const int m = 2 + static_cast<int>(rng.uniform() * 4);
    const auto slots = event_slots(c, m, kSeparation, rng.uniform(0, 6.3));
    std::vector<Vec3> others = slots;
    const int n = static_cast<int>(rng.uniform() * 6);
    for (int k = 0; k < n; ++k) {
      const Vec3 q = slots[0] + Vec3(rng.uniform(-1.2, 1.2), rng.uniform(-1.2, 1.2), 0);
      if ((q - slots[0]).norm() >= 0.53) others.push_back(q);
    }
    const Vec3 h = hover_point(space, c, slots[0], others, kOffset, kKeep, 0.05);
    const double d = (h - slots[0]).norm();
    const bool ok_move = std::abs(d) < 1e-15 || std::abs(d - kOffset) < 1e-12 || std::abs(d - kOffset / 2) < 1e-12;
    const bool ok_clear = space.wall_distance(h, 0.05) >= 0.05 || h == slots[0];
    bool ok_claims = true;
    for (const Vec3& q : others) {
      const double before = (slots[0] - q).norm(), after = (h - q).norm();
      if (before > 1e-12 && after < std::min(before, kKeep) - 1e-12) ok_claims = false;
    }
    if (!(ok_move && ok_clear && ok_claims)) {
      std::printf("failed at trial %d (seed 20261222)\n", trial);
      ADD_FAILURE() << "trial " << trial << ": move " << d << " clear " << ok_clear << " claims " << ok_claims;
      return;
    }
    (d > 0 ? moved : kept) += 1;
  }
  EXPECT_GT(moved, 100);
  EXPECT_GT(kept, 50);
}
