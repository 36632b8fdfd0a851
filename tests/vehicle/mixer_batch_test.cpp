// The batched mixer (vehicle/mixer_batch.hpp) against Mixer::mix, which it mirrors: every output bit for
// bit, for any number of vehicles (every remainder of the four lanes), each set of lanes, mixed airframes
// and layouts in one batch, and requests inside the range, beyond it by thrust (a common shift) and beyond
// it by torque (centred, then clipped).
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/rng.hpp"
#include "vehicle/mixer_batch.hpp"
#include "vehicle/quadcopter.hpp"
#include "vehicle/quadcopter_params.hpp"

using namespace ef;
using namespace ef::vehicle;

namespace {

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

void expect_lanes_match_scalar(BatchLanes lanes, const char* name) {
  Rng rng(17);
  int shifted = 0, clipped = 0, inside = 0;
  for (const std::size_t n : {1u, 2u, 3u, 4u, 5u, 7u, 8u, 9u, 13u, 17u}) {
    std::vector<std::unique_ptr<Quadcopter>> quads;
    for (std::size_t k = 0; k < n; ++k) {
      QuadcopterParams p = crazyflie2(k % 3 == 1 ? RotorLayout::plus : RotorLayout::x);
      if (k % 5 == 2) p.mass *= 1.3;
      if (k % 4 == 3) p.min_rotor_speed = 300.0;  // a floor: the shift up
      quads.push_back(std::make_unique<Quadcopter>(p));
    }
    std::vector<const Quadcopter*> q;
    for (auto& v : quads) q.push_back(v.get());
    std::vector<Wrench> wrenches(n);
    std::vector<MixerOutput> out(n);
    std::vector<const Wrench*> w;
    std::vector<MixerOutput*> o;
    for (std::size_t k = 0; k < n; ++k) {
      w.push_back(&wrenches[k]);
      o.push_back(&out[k]);
    }
    for (int trial = 0; trial < 400; ++trial) {
      for (std::size_t k = 0; k < n; ++k) {
        const double hover = q[k]->params().mass * q[k]->params().gravity;
        const double torque = rng.below(4) == 0 ? 2e-2 : 2e-4;  // sometimes more than the rotors span
        wrenches[k] = Wrench(hover * rng.uniform(0.0, 2.2), rng.uniform(-torque, torque), rng.uniform(-torque, torque),
                             rng.uniform(-torque, torque) * 0.1);
        if (trial % 50 == 7) wrenches[k].tail<3>().setZero();
      }
      mix_wrenches(q.data(), w.data(), o.data(), n, lanes);
      for (std::size_t k = 0; k < n; ++k) {
        const MixerOutput expected = q[k]->mixer().mix(wrenches[k]);
        const RotorVector f = q[k]->mixer().thrusts_for(wrenches[k]);
        const double span = q[k]->mixer().max_thrust() - q[k]->mixer().min_thrust();
        if (f.maxCoeff() - f.minCoeff() > span)
          ++clipped;
        else if (f.maxCoeff() > q[k]->mixer().max_thrust() || f.minCoeff() < q[k]->mixer().min_thrust())
          ++shifted;
        else
          ++inside;
        for (int i = 0; i < 4; ++i) {
          ASSERT_EQ(bits(out[k].rotor_speed[i]), bits(expected.rotor_speed[i]))
              << name << " n " << n << " vehicle " << k << " trial " << trial << " rotor " << i;
          ASSERT_EQ(bits(out[k].achieved[i]), bits(expected.achieved[i]))
              << name << " n " << n << " vehicle " << k << " trial " << trial << " wrench " << i;
        }
        ASSERT_EQ(out[k].thrust_limited, expected.thrust_limited) << name << " n " << n << " vehicle " << k << " trial " << trial;
        ASSERT_EQ(out[k].torque_limited, expected.torque_limited) << name << " n " << n << " vehicle " << k << " trial " << trial;
      }
    }
  }
  // Each of the mixer's three cases was met many times.
  EXPECT_GT(inside, 1000);
  EXPECT_GT(shifted, 1000);
  EXPECT_GT(clipped, 1000);
}

}  // namespace

TEST(MixerBatch, EveryOutputIsTheScalarMixersBitForBit) { expect_lanes_match_scalar(BatchLanes::automatic, "automatic"); }
TEST(MixerBatch, Sse2LanesBitForBit) { expect_lanes_match_scalar(BatchLanes::sse2, "sse2"); }
TEST(MixerBatch, Avx2LanesBitForBit) {
  if (!batch_lanes_available(BatchLanes::avx2)) GTEST_SKIP() << "this processor has no AVX2";
  expect_lanes_match_scalar(BatchLanes::avx2, "avx2");
}
