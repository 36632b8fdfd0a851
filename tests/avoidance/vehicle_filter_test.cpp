// The per-vehicle filter from neighbour messages against the batched one: the same set-point for every
// vehicle, bit for bit, on dense random crowds (2-D and 3-D, passive vehicles, coincident and lattice
// positions for exact distance ties, shuffled ids and message orders).
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <numeric>
#include <vector>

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

TEST(VehicleFilter, EqualsTheBatchedFilterBitForBit) {
  int compared = 0, constrained = 0, shifted = 0, slowed = 0, handed_over = 0, passive = 0, selected = 0;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    Rng rng(seed);
    const bool flat = seed % 2 == 0;
    AvoidanceConfig config;
    if (!flat && seed % 3 == 0) config.vertical_share = 0.3;  // the pass's vertical part goes by id order
    const std::size_t n = 18 + rng.below(30);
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

    // Every other seed, each vehicle's current command (the neighbours' credit reads it); else none, and
    // the measured velocities stand in.
    const bool with_commands = seed % 2 == 0;
    std::vector<Vec3> commands;
    if (with_commands)
      for (std::size_t i = 0; i < n; ++i)
        commands.push_back(states[i].velocity + Vec3(rng.uniform(-0.4, 0.4), rng.uniform(-0.4, 0.4), flat ? 0.0 : rng.uniform(-0.2, 0.2)));

    std::vector<Setpoint> batched = references;
    SafetyFilter filter(config);
    filter.filter(states, batched, marks, index_ids ? std::span<const int>() : std::span<const int>(ids), commands);

    std::vector<NeighbourMessage> messages(n);
    for (std::size_t i = 0; i < n; ++i) {
      messages[i] = NeighbourMessage{ids[i], states[i], references[i], marks[i] != 0, 1.0, 1.0, std::nullopt};
      if (with_commands) messages[i].command = commands[i];
    }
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
      const Setpoint alone = filter_vehicle(config, messages[i], heard(i));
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
    }
    for (std::size_t i = 0; i < n; ++i) {
      int near = 0;
      for (std::size_t j = 0; j < n; ++j) near += j != i && (states[j].position - states[i].position).norm() < 2.0;
      selected += near > 16;
    }
  }
  // The comparison covered every path: the barrier, the shift, the braking, the handover, passive
  // vehicles, and the 16-nearest selection.
  EXPECT_GT(constrained, 200);
  EXPECT_GT(shifted, 20);
  EXPECT_GT(slowed, 50);
  EXPECT_GT(handed_over, 20);
  EXPECT_GT(passive, 100);
  EXPECT_GT(selected, 200);
  std::printf("[ per vehicle ] %d set-points compared: %d barrier, %d shifted, %d slowed, %d partial authority, "
              "%d passive, %d with more than 16 within 2 m\n",
              compared, constrained, shifted, slowed, handed_over, passive, selected);
}

}  // namespace
}  // namespace ef::avoidance
