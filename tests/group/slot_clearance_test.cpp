// Slots and coverage targets in the clear part of the free space (slot_manager.hpp with a FreeSpace,
// resolve_separation with one), against the rules written out here with plain distance loops and brute
// force (tests/core/brute_walls.hpp): random crowds of events near the domain's sides, blocked cells and
// obstacle boxes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "../core/brute_walls.hpp"
#include "../core/debug_share.hpp"
#include "core/free_space.hpp"
#include "core/grid.hpp"
#include "core/rng.hpp"
#include "group/dispatch/slot_manager.hpp"
#include "group/dispatch/slots.hpp"

using namespace ef;
using namespace ef::dispatch;
using testing_walls::BruteWalls;

namespace {

using ef::testing::kShare;

constexpr double kSeparation = 0.5;
constexpr double kClearance = 0.05;  // the avoidance's wall clearance (AvoidanceConfig::wall_clearance)

struct World {
  Grid grid;
  std::vector<Box> boxes;
};

// A 10 m x 8 m domain of 0.5 m cells, about a tenth blocked, and two boxes not aligned to the cells,
// rasterised as a scenario does (scenario.md, "Discretisation").
World random_world(Rng& rng) {
  World w{Grid(2, {0, 0, 0}, {10, 8, 0}, {20, 16, 1}), {}};
  for (std::size_t c = 0; c < w.grid.size(); ++c) w.grid.set_blocked(c, rng.uniform() < 0.1);
  for (int b = 0; b < 2; ++b) {
    const Vec3 lo(rng.uniform(0, 9), rng.uniform(0, 7), 0);
    w.boxes.push_back(Box{lo, lo + Vec3(rng.uniform(0.3, 1.8), rng.uniform(0.3, 1.8), 0)});
  }
  for (const Box& b : w.boxes) w.grid.block_box(b);
  return w;
}

// A point near the walls (within 0.6 m of a side, a blocked cell or a box; outside the solids, maybe not clear).
Vec3 point_near_walls(const BruteWalls& brute, Rng& rng) {
  for (;;) {
    const Vec3 p(rng.uniform(0, 10), rng.uniform(0, 8), 0);
    if (!brute.in_solid(p) && brute.distance(p) < 0.6) return p;
  }
}

bool is_ring(const Vec3& centre, const std::vector<Vec3>& slots) {
  if (slots.size() < 2) return false;
  const double r = (slots[0] - centre).norm(), chord = (slots[0] - slots[1]).norm();
  for (std::size_t k = 0; k < slots.size(); ++k) {
    if (std::abs((slots[k] - centre).norm() - r) > 1e-9) return false;
    if (std::abs((slots[k] - slots[(k + 1) % slots.size()]).norm() - chord) > 1e-9) return false;
  }
  return true;
}

double nearest(const Vec3& p, const std::vector<Vec3>& points) {
  double best = std::numeric_limits<double>::infinity();
  for (const Vec3& q : points) best = std::min(best, (p - q).norm());
  return best;
}

// The rule for one call, written out; returns "" or what is broken.
std::string breaks_rule(const BruteWalls& brute, const Vec3& centre, int uavs, double spacing,
                        const std::vector<Vec3>& slots, const std::vector<Vec3>& claimed, bool& ring) {
  if (static_cast<int>(slots.size()) != uavs) return "wrong number of slots";
  const double r = slot_radius(uavs, kSeparation);
  for (std::size_t i = 0; i < slots.size(); ++i) {
    if (!brute.clear(slots[i], kClearance)) return "slot " + std::to_string(i) + " not clear";
    if (std::abs((slots[i] - centre).norm() - r) > kSeparation + 1e-9) return "slot more than a separation off the ring";
    if (nearest(slots[i], claimed) < spacing - 1e-9) return "slot nearer than the spacing to a claim";
    for (std::size_t j = i + 1; j < slots.size(); ++j)
      if ((slots[i] - slots[j]).norm() < kSeparation - 1e-9) return "two slots nearer than the separation";
  }
  ring = is_ring(centre, slots);
  if (!ring) {
    // Placed one by one: the spacing between them too.
    for (std::size_t i = 0; i < slots.size(); ++i)
      for (std::size_t j = i + 1; j < slots.size(); ++j)
        if ((slots[i] - slots[j]).norm() < spacing - 1e-9) return "slots placed one by one nearer than the spacing";
  } else if (const double chord = (slots[0] - slots[1]).norm(); chord < spacing) {
    // A ring whose UAVs rest farther apart: where they rest (the ring scaled to the spacing) fits too.
    for (const Vec3& p : slots) {
      const Vec3 rest = centre + (p - centre) * (spacing / chord);
      if (!brute.clear(rest, kClearance)) return "the ring's rest place not clear";
      if (nearest(rest, claimed) < spacing - 1e-9) return "the ring's rest place nearer than the spacing to a claim";
    }
  }
  return "";
}

}  // namespace

TEST(SlotClearance, EventsPlacedOneAfterAnotherNearWallsKeepEveryRule) {
  int placed = 0, waited = 0, rings = 0, one_by_one = 0, ring_chord_short = 0;
  for (std::uint64_t seed = 1; seed <= 60 / kShare; ++seed) {
    Rng rng(seed);
    const World w = random_world(rng);
    const BruteWalls brute(w.grid, w.boxes);
    const FreeSpace space(w.grid, w.boxes, kClearance);
    ASSERT_EQ(space.clearance(), kClearance);
    const double spacing = rng.uniform() < 0.5 ? 0.53 : rng.uniform(0.5, 0.9);  // 0.53: the safety distance
    // UAVs out of service, landed near the walls: claims from the start.
    std::vector<Vec3> claimed;
    for (int k = static_cast<int>(rng.below(3)); k > 0; --k) claimed.push_back(point_near_walls(brute, rng));
    for (int e = 0; e < 12; ++e) {
      const Vec3 centre = point_near_walls(brute, rng);
      const int uavs = 1 + static_cast<int>(rng.below(5));
      const auto slots = place_slots(space, centre, uavs, kSeparation, claimed, spacing);
      if (slots.empty()) {
        ++waited;
        continue;
      }
      bool ring = false;
      const std::string broken = breaks_rule(brute, centre, uavs, spacing, slots, claimed, ring);
      ASSERT_EQ(broken, "") << "seed " << seed << " event " << e << " at " << centre.transpose() << ", " << uavs
                            << " UAVs, spacing " << spacing;
      ++placed;
      rings += ring;
      one_by_one += !ring && uavs > 1;
      ring_chord_short += ring && (slots[0] - slots[1]).norm() < spacing;
      claimed.insert(claimed.end(), slots.begin(), slots.end());
    }
  }
  EXPECT_GT(placed, 400 / kShare);
  EXPECT_GT(rings, 150 / kShare);
  EXPECT_GT(one_by_one, 20 / kShare);
  EXPECT_GT(ring_chord_short, 50 / kShare);
  std::printf("[ slots ] %d events placed (%d rings, %d of them narrower than the spacing; %d placed one by one), "
              "%d waiting for room\n",
              placed, rings, ring_chord_short, one_by_one, waited);
}

// replace_slot: a clear point within one separation of the event's ring, the spacing from every claim; the
// nearest such point to `near` of its own polar lattice (17 radii, 144 angles). Checked against a fine
// square lattice (3 cm): wherever the square lattice finds a point with a margin delta that covers the polar
// lattice's coarseness (any point of the annulus lies within delta of a polar point), replace_slot must find
// one, no farther from `near` than that point plus delta.
TEST(SlotClearance, ReplaceSlotFindsAClearPointWhereALatticeDoes) {
  int found = 0, none = 0, compared = 0;
  for (std::uint64_t seed = 100; seed < 100 + 50 / kShare; ++seed) {
    Rng rng(seed);
    const World w = random_world(rng);
    const BruteWalls brute(w.grid, w.boxes);
    const FreeSpace space(w.grid, w.boxes, kClearance);
    for (int e = 0; e < 6; ++e) {
      const Vec3 centre = point_near_walls(brute, rng);
      const int uavs = 2 + static_cast<int>(rng.below(4));
      const double spacing = rng.uniform(0.5, 0.9);
      // Claims: some of the event's ring places and a crowd around it (the other slots, failed UAVs).
      std::vector<Vec3> claimed;
      for (int k = 1 + static_cast<int>(rng.below(12)); k > 0; --k) {
        const double a = rng.uniform(0, 2 * std::numbers::pi), rho = rng.uniform(0, 2.0);
        claimed.push_back(centre + rho * Vec3(std::cos(a), std::sin(a), 0));
      }
      const Vec3 near = claimed.front();
      const auto got = replace_slot(space, centre, uavs, kSeparation, claimed, spacing, near);
      const double r = slot_radius(uavs, kSeparation);
      const double inner = std::max(0.0, r - kSeparation), outer = r + kSeparation;
      const double delta = std::hypot(0.5 * (outer - inner) / 16.0, outer * std::numbers::pi / 144.0) + 1e-9;
      // The square lattice's best witness with the margin.
      double best = std::numeric_limits<double>::infinity();
      const double h = 0.03;
      for (double x = centre.x() - outer; x <= centre.x() + outer; x += h)
        for (double y = centre.y() - outer; y <= centre.y() + outer; y += h) {
          const Vec3 p(x, y, centre.z());
          const double rho = (p - centre).norm();
          if (rho < inner || rho > outer) continue;
          if (!brute.in_domain(p) || brute.in_solid(p) || brute.distance(p) < kClearance + delta) continue;
          if (nearest(p, claimed) < spacing + delta) continue;
          best = std::min(best, (p - near).norm());
        }
      const std::string where = "seed " + std::to_string(seed) + " event " + std::to_string(e);
      if (got) {
        ++found;
        EXPECT_TRUE(brute.clear(*got, kClearance)) << where << ": " << got->transpose();
        EXPECT_GE(nearest(*got, claimed), spacing - 1e-9) << where;
        EXPECT_LE(std::abs((*got - centre).norm() - r), kSeparation + 1e-9) << where;
        if (std::isfinite(best)) {
          EXPECT_LE((*got - near).norm(), best + delta) << where;
          ++compared;
        }
      } else {
        ++none;
        EXPECT_FALSE(std::isfinite(best)) << where << ": none found, but a lattice point " << best << " from `near`";
      }
    }
  }
  EXPECT_GT(found, 150 / kShare);
  EXPECT_GT(none, 20 / kShare);
  EXPECT_GT(compared, 100 / kShare);
  std::printf("[ replace_slot ] %d found (%d compared with the lattice's nearest), %d none\n", found, compared, none);
}

// Coverage targets: raw targets anywhere (in boxes, in blocked cells, on and beyond the sides) come back
// clear; without the space (the negative control) some lie nearer than the clearance to a wall.
TEST(SlotClearance, ResolvedTargetsAreClear) {
  int targets = 0, unclear_without = 0;
  for (std::uint64_t seed = 200; seed < 200 + 60 / kShare; ++seed) {
    Rng rng(seed);
    const World w = random_world(rng);
    const BruteWalls brute(w.grid, w.boxes);
    const FreeSpace space(w.grid, w.boxes, kClearance);
    std::vector<Vec3> raw, fixed;
    for (int k = 0; k < 10; ++k) {
      const int kind = static_cast<int>(rng.below(4));
      Vec3 p;
      if (kind == 0 && !w.boxes.empty()) {  // inside a box
        const Box& b = w.boxes[rng.below(w.boxes.size())];
        p = Vec3(rng.uniform(b.min.x(), b.max.x()), rng.uniform(b.min.y(), b.max.y()), 0);
      } else if (kind == 1) {  // on or beyond a side
        p = Vec3(rng.uniform() < 0.5 ? rng.uniform(-0.3, 0.02) : rng.uniform(0, 10), rng.uniform(-0.3, 8.3), 0);
      } else {
        p = point_near_walls(brute, rng);
      }
      raw.push_back(p);
    }
    for (int k = static_cast<int>(rng.below(4)); k > 0; --k) fixed.push_back(point_near_walls(brute, rng));
    const auto with = resolve_separation(raw, fixed, kSeparation, w.grid, 200, &space);
    const auto without = resolve_separation(raw, fixed, kSeparation, w.grid, 200);
    ASSERT_EQ(with.size(), raw.size());
    for (std::size_t k = 0; k < with.size(); ++k) {
      EXPECT_TRUE(brute.clear(with[k], kClearance)) << "seed " << seed << " target " << k << " raw "
                                                    << raw[k].transpose() << " -> " << with[k].transpose();
      unclear_without += !brute.clear(without[k], kClearance);
      ++targets;
    }
  }
  EXPECT_GT(unclear_without, 50 / kShare);
  std::printf("[ targets ] %d clear; without the space %d not clear\n", targets, unclear_without);
}
