// model_id (vehicle/model_id.hpp): equal parameters share an id, any field changed gives another, a copied
// Quadcopter carries its model's id, and the batched step follows a vehicle given another model in place.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "vehicle/model_id.hpp"
#include "vehicle/quadcopter.hpp"
#include "vehicle/quadcopter_batch.hpp"

using namespace ef;
using namespace ef::vehicle;

TEST(ModelId, EqualParametersShareAnIdAndEveryFieldCounts) {
  const QuadcopterParams base = crazyflie2();
  EXPECT_EQ(model_id(base), model_id(crazyflie2()));
  std::vector<QuadcopterParams> changed(14, base);
  changed[0].name = "other";
  changed[1].mass *= 1.0 + 1e-15;
  changed[2].inertia.z() *= 2.0;
  changed[3].arm_length *= 1.1;
  changed[4].thrust_coefficient *= 1.1;
  changed[5].yaw_torque_ratio *= 1.1;
  changed[6].rotor_inertia *= 1.1;
  changed[7].min_rotor_speed = 10.0;
  changed[8].max_rotor_speed *= 1.1;
  changed[9].motor_time_constant *= 1.1;
  changed[10].drag.y() *= 1.1;
  changed[11].gravity = 9.80665;
  changed[12].layout = RotorLayout::plus;
  changed[13].min_rotor_speed = -0.0;  // another bit pattern of the same value
  for (std::size_t k = 0; k < changed.size(); ++k) {
    EXPECT_NE(model_id(changed[k]), model_id(base)) << "field " << k;
    EXPECT_EQ(model_id(changed[k]), model_id(changed[k])) << "field " << k;
  }
  const Quadcopter a(base), b(changed[1]);
  Quadcopter c = a;
  EXPECT_EQ(c.model(), a.model());
  c = b;
  EXPECT_EQ(c.model(), b.model());
  EXPECT_NE(a.model(), b.model());
}

TEST(ModelId, TheBatchedStepFollowsAVehicleGivenAnotherModelInPlace) {
  QuadcopterParams heavy = crazyflie2();
  heavy.mass *= 1.5;
  std::vector<Quadcopter> fleet(4, Quadcopter(crazyflie2()));
  for (int round = 0; round < 2; ++round) {
    if (round == 1) fleet[2] = Quadcopter(heavy);  // same address, another model
    std::vector<Quadcopter> scalar = fleet;
    std::vector<Quadcopter*> quads;
    std::vector<const RotorVector*> commands;
    const RotorVector hover = RotorVector::Constant(crazyflie2().hover_rotor_speed());
    for (auto& q : fleet) {
      quads.push_back(&q);
      commands.push_back(&hover);
    }
    for (int step = 0; step < 200; ++step) {
      step_quadcopters(quads.data(), commands.data(), quads.size(), 1e-3);
      for (auto& q : scalar) q.step(hover, 1e-3);
    }
    for (std::size_t k = 0; k < fleet.size(); ++k)
      for (int i = 0; i < StateIndex::size; ++i)
        ASSERT_EQ(fleet[k].state_vector()[i], scalar[k].state_vector()[i]) << "round " << round << " vehicle " << k;
  }
  // The heavy one sank under the hover speed of the light one.
  EXPECT_LT(fleet[2].position().z(), fleet[0].position().z());
}
