// The per-vehicle filter from neighbour messages against the batched one, with walls (a FreeSpace of random
// blocked cells and obstacle boxes around and among the crowd): the same set-point for every vehicle, bit
// for bit, as tests/avoidance/vehicle_filter_test.cpp checks without walls. Vehicles near the walls, inside
// their clearance and inside the solids, and fleets of one and two (a lone vehicle is filtered too).
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <memory>
#include <numeric>
#include <vector>

#include "core/free_space.hpp"
#include "core/grid.hpp"
#include "core/rng.hpp"
#include "individual/avoidance/safety_filter.hpp"
#include "individual/avoidance/vehicle_filter.hpp"

namespace ef::avoidance {
namespace {

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }
bool same_bits(const Vec3& a, const Vec3& b) {
  return same_bits(a.x(), b.x()) && same_bits(a.y(), b.y()) && same_bits(a.z(), b.z());
}
bool same_bits(const Setpoint& a, const Setpoint& b) {
  return same_bits(a.position, b.position) && same_bits(a.velocity, b.velocity) &&
         same_bits(a.acceleration, b.acceleration) && same_bits(a.yaw, b.yaw);
}

template <class T>
void shuffle(std::vector<T>& v, Rng& rng) {
  for (std::size_t k = v.size(); k > 1; --k) std::swap(v[k - 1], v[rng.below(k)]);
}

// Walls around and among the crowd in [0, side]^2: a domain a little wider than it (in 3-D, z in [0.3, 1.7]),
// with cells of 0.35 to 0.6 m, about a tenth of them blocked, and two boxes not aligned to the cells.
std::shared_ptr<const FreeSpace> random_walls(Rng& rng, double side, bool flat, double clearance) {
  const double cell = rng.uniform(0.35, 0.6);
  const double lo = -rng.uniform(0.0, 0.4), hi = side + rng.uniform(0.0, 0.4);
  const int n = std::max(2, static_cast<int>(std::ceil((hi - lo) / cell)));
  Grid grid = flat ? Grid(2, {lo, lo, 0}, {hi, hi, 0}, {n, n, 1})
                   : Grid(3, {lo, lo, 0.3}, {hi, hi, 1.7}, {n, n, 3});
  for (std::size_t c = 0; c < grid.size(); ++c) grid.set_blocked(c, rng.uniform() < 0.1);
  std::vector<Box> boxes;
  for (int b = 0; b < 2; ++b) {
    const Vec3 corner(rng.uniform(lo, hi), rng.uniform(lo, hi), 0.3);
    boxes.push_back(Box{corner, corner + Vec3(rng.uniform(0.2, 0.9), rng.uniform(0.2, 0.9), rng.uniform(0.3, 1.4))});
  }
  return std::make_shared<const FreeSpace>(grid, boxes, clearance);
}

TEST(VehicleFilter, EqualsTheBatchedFilterBitForBitWithWalls) {
  int walled = 0, in_clearance = 0, in_solid = 0, lone = 0;
  int compared = 0, constrained = 0, shifted = 0, slowed = 0, handed_over = 0, passive = 0, selected = 0;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    Rng rng(seed);
    const bool flat = seed % 2 == 0;
    AvoidanceConfig config;
    if (!flat && seed % 3 == 0) config.vertical_share = 0.3;  // the pass's vertical part goes by id order
    // Every seventh seed a fleet of one or two: the walls alone act.
    const std::size_t n = seed % 7 == 0 ? 1 + rng.below(2) : 18 + rng.below(30);
    // Dense (many within each other's reach: the selection, the barrier, the handover) or sparse (pairs:
    // layer 1's shift and braking).
    const bool dense = seed % 4 < 2;
    const double side = (dense ? 0.45 : 1.3) * std::sqrt(static_cast<double>(n));
    std::vector<VehicleState> states(n);
    std::vector<Setpoint> references(n);
    std::vector<std::uint8_t> marks(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      Vec3 p(rng.uniform(0, side), rng.uniform(0, side), flat ? 1.0 : rng.uniform(0.5, 1.5));
      if (rng.uniform() < 0.3) p = (p / 0.4).array().round().matrix() * 0.4;  // a lattice: equal distances
      if (i == 1 && seed % 4 == 1) p = states[0].position;                     // a coincident pair
      states[i].position = p;
      states[i].velocity = Vec3(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), flat ? 0.0 : rng.uniform(-0.2, 0.2));
      references[i].position = p + Vec3(rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), flat ? 0.0 : rng.uniform(-0.1, 0.1));
      references[i].velocity = Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), flat ? 0.0 : rng.uniform(-0.3, 0.3));
      references[i].acceleration = Vec3(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), 0.0);
      references[i].yaw = rng.uniform(-3, 3);
      marks[i] = rng.uniform() < 0.15;
    }
    // Ids: distinct, in shuffled order; every third seed the index itself, passed as no ids at all.
    const bool index_ids = seed % 3 == 0;
    std::vector<int> ids(n);
    std::iota(ids.begin(), ids.end(), 0);
    if (!index_ids) {
      for (int& id : ids) id = 3 * id + 7;
      shuffle(ids, rng);
    }

    const auto space = random_walls(rng, side, flat, config.wall_clearance);
    std::vector<Setpoint> batched = references, open = references;
    SafetyFilter filter(config, space);
    filter.filter(states, batched, marks, index_ids ? std::span<const int>() : std::span<const int>(ids));
    SafetyFilter(config).filter(states, open, marks, index_ids ? std::span<const int>() : std::span<const int>(ids));

    std::vector<NeighbourMessage> messages(n);
    for (std::size_t i = 0; i < n; ++i)
      messages[i] = NeighbourMessage{ids[i], states[i], references[i], marks[i] != 0, 1.0, 1.0, std::nullopt};
    // What vehicle i hears: every other vehicle's message, in an order of its own.
    const auto heard = [&](std::size_t i) {
      std::vector<NeighbourMessage> out;
      for (std::size_t j = 0; j < n; ++j)
        if (j != i) out.push_back(messages[j]);
      shuffle(out, rng);
      return out;
    };
    std::vector<double> authority(n), speed_scale(n);
    for (std::size_t i = 0; i < n; ++i) authority[i] = vehicle_authority(config, messages[i], heard(i));
    for (std::size_t i = 0; i < n; ++i) messages[i].authority = authority[i];
    for (std::size_t i = 0; i < n; ++i) speed_scale[i] = vehicle_speed_scale(config, messages[i], heard(i));
    for (std::size_t i = 0; i < n; ++i) messages[i].speed_scale = speed_scale[i];
    for (std::size_t i = 0; i < n; ++i) {
      const Setpoint alone = filter_vehicle(config, messages[i], heard(i), space.get());
      EXPECT_TRUE(same_bits(authority[i], filter.pass_authority(i)))
          << "seed " << seed << " vehicle " << i << ": authority " << authority[i] << " vs " << filter.pass_authority(i);
      EXPECT_TRUE(same_bits(speed_scale[i], filter.pass_speed_scale(i)))
          << "seed " << seed << " vehicle " << i << ": speed scale " << speed_scale[i] << " vs "
          << filter.pass_speed_scale(i);
      EXPECT_TRUE(same_bits(alone, batched[i]))
          << "seed " << seed << " vehicle " << i << " (id " << ids[i] << "): velocity (" << alone.velocity.transpose()
          << ") vs (" << batched[i].velocity.transpose() << ")";
      ++compared;
      const bool changed = !same_bits(batched[i], references[i]);
      constrained += changed && batched[i].position == states[i].position;
      shifted += changed && batched[i].position != states[i].position;
      slowed += speed_scale[i] < 1.0;
      handed_over += authority[i] > 0.0 && authority[i] < 1.0;
      passive += marks[i] != 0;
      walled += !same_bits(batched[i], open[i]);
      in_clearance += !space->in_solid(states[i].position) && space->wall_distance(states[i].position, 1.0) < space->clearance();
      in_solid += space->in_solid(states[i].position);
      lone += n == 1;
    }
    for (std::size_t i = 0; i < n; ++i) {
      int near = 0;
      for (std::size_t j = 0; j < n; ++j) near += j != i && (states[j].position - states[i].position).norm() < 2.0;
      selected += near > 16;
    }
  }
  // The comparison covered every path: the barrier, the shift, the braking, the handover, passive
  // vehicles, and the 16-nearest selection; and the walls changed many set-points, some of vehicles inside
  // the clearance or a solid, some of a lone vehicle.
  EXPECT_GT(walled, 200);
  EXPECT_GT(in_clearance, 20);
  EXPECT_GT(in_solid, 50);
  EXPECT_GT(lone, 2);
  EXPECT_GT(constrained, 200);
  EXPECT_GT(shifted, 20);
  EXPECT_GT(slowed, 50);
  EXPECT_GT(handed_over, 20);
  EXPECT_GT(passive, 100);
  EXPECT_GT(selected, 200);
  std::printf("[ per vehicle, walls ] %d set-points compared: %d barrier, %d shifted, %d slowed, %d partial authority, "
              "%d passive, %d with more than 16 within 2 m; %d changed by the walls, %d inside the clearance, %d in "
              "a solid, %d alone\n",
              compared, constrained, shifted, slowed, handed_over, passive, selected, walled, in_clearance, in_solid,
              lone);
}

}  // namespace
}  // namespace ef::avoidance
