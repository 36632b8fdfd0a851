// The batched step (vehicle/quadcopter_batch.hpp) against the scalar model it mirrors: every vehicle ends
// each step exactly where Quadcopter::step puts it, bit for bit, over long random flights, for any
// number of vehicles (every remainder of the four lanes), each set of lanes (SSE2, AVX2), mixed airframes, wind, and vehicles the
// lanes hand back to the scalar step (a rotor fault, no motor lag).
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "core/rng.hpp"
#include "vehicle/quadcopter.hpp"
#include "vehicle/quadcopter_batch.hpp"
#include "vehicle/quadcopter_params.hpp"

using namespace ef;
using namespace ef::vehicle;

namespace {

const char* name(BatchLanes lanes) {
  switch (lanes) {
    case BatchLanes::automatic: return "automatic";
    case BatchLanes::sse2: return "sse2";
    case BatchLanes::avx2: return "avx2";
  }
  return "?";
}

void expect_lanes_match_scalar(BatchLanes lanes) {
  Rng rng(91);
  for (const std::size_t n : {1u, 2u, 3u, 4u, 5u, 7u, 8u, 9u, 13u, 17u}) {
    std::vector<std::unique_ptr<Quadcopter>> scalar, batched;
    for (std::size_t k = 0; k < n; ++k) {
      QuadcopterParams p = crazyflie2();
      if (k % 3 == 1) p = model_by_name("crazyflie2", k % 2 ? RotorLayout::plus : RotorLayout::x);
      if (k % 5 == 2) p.mass *= 1.3;         // another airframe in the same batch
      if (k % 7 == 3) p.motor_time_constant = 0.0;  // no lag: the scalar step
      scalar.push_back(std::make_unique<Quadcopter>(p));
      scalar.back()->reset_hover(Vec3(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(0.5, 2)), rng.uniform(-3, 3));
      scalar.back()->set_velocity(Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-0.3, 0.3)));
      scalar.back()->set_body_rates(Vec3(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-1, 1)));
      if (k % 4 == 1) scalar.back()->set_air_velocity(Vec3(rng.uniform(-3, 3), rng.uniform(-3, 3), 0.2));
      if (k % 6 == 5) scalar.back()->set_rotor_efficiency(RotorVector(1.0, 0.6, 1.0, 1.0));  // the scalar step
      batched.push_back(std::make_unique<Quadcopter>(*scalar.back()));
    }
    std::vector<Quadcopter*> quads;
    for (auto& q : batched) quads.push_back(q.get());
    std::vector<RotorVector> commands(n);
    std::vector<const RotorVector*> command_ptrs;
    for (auto& c : commands) command_ptrs.push_back(&c);
    for (int step = 0; step < 1500; ++step) {
      for (std::size_t k = 0; k < n; ++k) {
        const double hover = scalar[k]->params().hover_rotor_speed();
        // Mostly near hover, sometimes beyond the motor limits (the clamp).
        for (int i = 0; i < 4; ++i) commands[k][i] = hover * (rng.below(50) == 0 ? rng.uniform(-0.5, 3.0) : rng.uniform(0.9, 1.1));
        scalar[k]->step(commands[k], 1e-3);
      }
      step_quadcopters(quads.data(), command_ptrs.data(), n, 1e-3, lanes);
      for (std::size_t k = 0; k < n; ++k)
        for (int i = 0; i < StateIndex::size; ++i)
          ASSERT_EQ(batched[k]->state_vector()[i], scalar[k]->state_vector()[i])
              << name(lanes) << " n " << n << " vehicle " << k << " step " << step << " state " << i;
    }
  }
}

}  // namespace

// Each set of lanes on its own (the processor picks AVX2 where it has it; each must give the scalar bits).
TEST(QuadcopterBatch, EveryVehicleEndsWhereTheScalarStepPutsItBitForBit) { expect_lanes_match_scalar(BatchLanes::automatic); }
TEST(QuadcopterBatch, Sse2LanesBitForBit) { expect_lanes_match_scalar(BatchLanes::sse2); }
TEST(QuadcopterBatch, Avx2LanesBitForBit) {
  if (!batch_lanes_available(BatchLanes::avx2)) GTEST_SKIP() << "this processor has no AVX2";
  expect_lanes_match_scalar(BatchLanes::avx2);
}

