// A fleet stepped in parts, as the mission steps it (begin_step leaving the mixer to the caller, the
// mixers and the physics four at a time, end_step), against FlightStack::step one by one: every state bit
// for bit, over a flight with aggressive set-points (the mixer's limits), a landing, a disarm, a lost link
// and a measured position, for a fleet that is no multiple of the four lanes.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "individual/control/flight_stack.hpp"
#include "vehicle/mixer_batch.hpp"
#include "vehicle/quadcopter_batch.hpp"

using namespace ef;

namespace {

Setpoint reference(std::size_t k, int step) {
  const double t = step * 1e-3, phase = 0.7 * static_cast<double>(k);
  Setpoint sp;
  const double r = k % 3 == 0 ? 3.0 : 0.6;  // the first of three asks for more than the rotors give
  sp.position = Vec3(r * std::sin(1.3 * t + phase), r * std::sin(2.1 * t + phase), 1.0 + 0.3 * std::sin(t));
  sp.velocity = Vec3(1.3 * r * std::cos(1.3 * t + phase), 2.1 * r * std::cos(2.1 * t + phase), 0.3 * std::cos(t));
  sp.yaw = 0.5 * std::sin(0.4 * t + phase);
  sp.velocity_command = k % 5 == 4 && step % 700 < 100;
  return sp;
}

}  // namespace

TEST(FlightStackParts, MixersAndPhysicsTogetherGiveTheStepOneByOneBitForBit) {
  const std::size_t n = 11;
  std::vector<control::FlightStack> alone, together;
  for (std::size_t k = 0; k < n; ++k) {
    vehicle::QuadcopterParams p = vehicle::crazyflie2(k % 4 == 1 ? RotorLayout::plus : RotorLayout::x);
    if (k % 3 == 2) p.mass *= 1.2;
    alone.emplace_back(p);
    alone.back().reset_hover(Vec3(0.3 * static_cast<double>(k), 0.0, 1.0), 0.1 * static_cast<double>(k));
  }
  together = alone;
  int mixed_together = 0, limited = 0;
  for (int step = 0; step < 4000; ++step) {
    std::vector<vehicle::Quadcopter*> quads;
    std::vector<const vehicle::RotorVector*> commands;
    std::vector<const vehicle::Quadcopter*> mixing;
    std::vector<const vehicle::Wrench*> wrenches;
    std::vector<vehicle::MixerOutput*> mixes;
    std::vector<std::size_t> stepped;
    for (std::size_t k = 0; k < n; ++k) {
      if (step == 300 && k == 2) {
        alone[k].land();
        together[k].land();
      }
      if (step == 2500 && k == 7) {
        alone[k].disarm();
        together[k].disarm();
      }
      if (k == 5 && step % 10 == 0) {
        const Vec3 m = alone[k].state().position + Vec3(0.01, -0.01, 0.0);
        alone[k].set_measurement(m, alone[k].state().velocity);
        together[k].set_measurement(m, together[k].state().velocity);
      }
      const bool link = !(k == 9 && step > 1000 && step < 1800);
      if (link)
        alone[k].step(reference(k, step));
      else
        alone[k].step_without_setpoint();
      const bool physics =
          link ? together[k].begin_step(reference(k, step), true) : together[k].begin_step_without_setpoint(true);
      if (!physics) continue;
      if (const vehicle::Wrench* w = together[k].pending_wrench()) {
        mixing.push_back(&together[k].quadcopter());
        wrenches.push_back(w);
        mixes.push_back(&together[k].mix_output());
      }
      quads.push_back(&together[k].physics());
      commands.push_back(&together[k].rotor_command());
      stepped.push_back(k);
    }
    mixed_together += static_cast<int>(mixing.size());
    vehicle::mix_wrenches(mixing.data(), wrenches.data(), mixes.data(), mixing.size());
    vehicle::step_quadcopters(quads.data(), commands.data(), quads.size(), control::FlightStack::step_seconds);
    for (const std::size_t k : stepped) together[k].end_step();
    for (std::size_t k = 0; k < n; ++k) {
      ASSERT_EQ(together[k].mode(), alone[k].mode()) << "vehicle " << k << " step " << step;
      for (int i = 0; i < vehicle::StateIndex::size; ++i)
        ASSERT_EQ(std::bit_cast<std::uint64_t>(together[k].quadcopter().state_vector()[i]),
                  std::bit_cast<std::uint64_t>(alone[k].quadcopter().state_vector()[i]))
            << "vehicle " << k << " step " << step << " state " << i;
      ASSERT_EQ(together[k].last_mix().thrust_limited, alone[k].last_mix().thrust_limited) << "vehicle " << k << " step " << step;
      if (alone[k].last_mix().thrust_limited || alone[k].last_mix().torque_limited) ++limited;
    }
  }
  // The control loop runs every second step: the mixers of all but the landed and the disarmed ran together.
  EXPECT_GT(mixed_together, 4000 / 2 * 9);
  EXPECT_GT(limited, 100);  // the mixer's limits were met
  EXPECT_EQ(alone[2].mode(), control::FlightMode::landed);
  EXPECT_NE(alone[7].mode(), control::FlightMode::flying);
}
