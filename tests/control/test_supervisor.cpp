// The supervisor (individual/control/supervisor.hpp): its rules against hand-counted time lines, and the
// flight stack carrying them out on the full quadcopter model (a lost link, a lost rotor, a weak rotor).
#include <cmath>

#include <gtest/gtest.h>

#include "individual/control/flight_stack.hpp"
#include "individual/control/supervisor.hpp"
#include "vehicle/quadcopter_params.hpp"

namespace ef::control {
namespace {

constexpr double dt = 0.001;
const double level = 1.0;            // cos(0)
const double tilted = std::cos(1.1);  // 63 degrees
const double upside_down = std::cos(1.6);

TEST(Supervisor, TheWatchdogHoldsAfterHalfASecondAndLandsAfterTwo) {
  Supervisor s;
  for (int k = 0; k < 100; ++k) ASSERT_EQ(s.check(dt, true, level, false), SupervisorVerdict::nominal);
  // Set-points stop: 499 ms without one is still nominal, the 500th check holds.
  for (int k = 1; k < 500; ++k) ASSERT_EQ(s.check(dt, false, level, false), SupervisorVerdict::nominal) << k;
  EXPECT_EQ(s.check(dt, false, level, false), SupervisorVerdict::holding);
  // One set-point ends the hold.
  EXPECT_EQ(s.check(dt, true, level, false), SupervisorVerdict::nominal);
  for (int k = 1; k < 500; ++k) s.check(dt, false, level, false);
  for (int k = 500; k < 2000; ++k) ASSERT_EQ(s.check(dt, false, level, false), SupervisorVerdict::holding) << k;
  EXPECT_EQ(s.check(dt, false, level, false), SupervisorVerdict::landing);
  // A landing is not called off by a late set-point.
  EXPECT_EQ(s.check(dt, true, level, false), SupervisorVerdict::landing);
  s.reset();
  EXPECT_EQ(s.check(dt, true, level, false), SupervisorVerdict::nominal);
}

TEST(Supervisor, ATiltBeyondSixtyDegreesForOneSecondOrBeyondNinetyAtOnceIsATumble) {
  Supervisor s;
  for (int k = 1; k < 1000; ++k) ASSERT_EQ(s.check(dt, true, tilted, false), SupervisorVerdict::nominal) << k;
  EXPECT_EQ(s.check(dt, true, tilted, false), SupervisorVerdict::cut);
  EXPECT_EQ(s.check(dt, true, level, false), SupervisorVerdict::cut);  // a cut is final
  // The time beyond 60 degrees must be unbroken.
  Supervisor t;
  for (int k = 0; k < 900; ++k) t.check(dt, true, tilted, false);
  t.check(dt, true, level, false);
  for (int k = 0; k < 900; ++k) ASSERT_EQ(t.check(dt, true, tilted, false), SupervisorVerdict::nominal);
  EXPECT_EQ(t.check(dt, true, upside_down, false), SupervisorVerdict::cut);
  // Exactly 60 degrees is not beyond it.
  Supervisor u;
  for (int k = 0; k < 3000; ++k) ASSERT_EQ(u.check(dt, true, std::cos(1.0471975511965976) + 1e-12, false), SupervisorVerdict::nominal);
}

TEST(Supervisor, HalfASecondOfSaturatedThrustMarksTheVehicleDegraded) {
  Supervisor s;
  for (int k = 0; k < 499; ++k) s.check(dt, true, level, true);
  EXPECT_FALSE(s.degraded());
  s.check(dt, true, level, false);  // the count starts again
  for (int k = 0; k < 499; ++k) s.check(dt, true, level, true);
  EXPECT_FALSE(s.degraded());
  s.check(dt, true, level, true);
  EXPECT_TRUE(s.degraded());
  s.check(dt, true, level, false);
  EXPECT_TRUE(s.degraded());  // it stays so
  EXPECT_EQ(s.verdict(), SupervisorVerdict::nominal);  // and flies on
}

Setpoint at(const Vec3& p) {
  Setpoint sp;
  sp.position = p;
  return sp;
}

// The link drops while the vehicle flies at 0.5 m/s. It flies its last set-point (a fixed point), holds
// where it is at 0.5 s, starts its landing at 2 s and ends on the ground, motors off.
TEST(SupervisedFlightStack, ALostLinkHoldsThenLands) {
  FlightStack fs(vehicle::crazyflie2());
  fs.reset_hover(Vec3(0, 0, 1));
  for (int k = 0; k < 4000; ++k) {
    Setpoint sp = at(Vec3(0.5 * 0.001 * k, 0, 1));
    sp.velocity = Vec3(0.5, 0, 0);
    fs.step(sp);
  }
  for (int k = 1; k <= 499; ++k) fs.step_without_setpoint();
  EXPECT_EQ(fs.supervisor().verdict(), SupervisorVerdict::nominal);
  fs.step_without_setpoint();
  EXPECT_EQ(fs.supervisor().verdict(), SupervisorVerdict::holding);
  const Vec3 held = fs.state().position;
  for (int k = 501; k < 2000; ++k) {
    fs.step_without_setpoint();
    ASSERT_EQ(fs.mode(), FlightMode::flying) << k;
    ASSERT_LT((fs.state().position - held).norm(), 0.1) << k;  // it holds near where the hold began
  }
  fs.step_without_setpoint();
  EXPECT_EQ(fs.mode(), FlightMode::landing);
  const Vec3 landing_at = fs.state().position;
  EXPECT_LT(fs.state().velocity.head<2>().norm(), 0.05);  // settled by then
  for (int k = 0; k < 6000 && fs.mode() != FlightMode::landed; ++k) fs.step_without_setpoint();
  EXPECT_EQ(fs.mode(), FlightMode::landed);
  EXPECT_NEAR(fs.state().position.z(), 0.0, 1e-12);
  EXPECT_LT((fs.state().position - landing_at).head<2>().norm(), 0.05);
}

// A rotor that stops: the vehicle cannot stay level, the supervisor cuts its motors, it falls.
TEST(SupervisedFlightStack, ALostRotorIsATumbleThatCutsTheMotors) {
  FlightStack fs(vehicle::crazyflie2());
  fs.reset_hover(Vec3(0, 0, 1));
  for (int k = 0; k < 500; ++k) fs.step(at(Vec3(0, 0, 1)));
  vehicle::RotorVector e = vehicle::RotorVector::Ones();
  e[0] = 0.0;
  fs.set_rotor_efficiency(e);
  int steps = 0;
  while (fs.mode() == FlightMode::flying && steps < 2000) {
    fs.step(at(Vec3(0, 0, 1)));
    ++steps;
  }
  EXPECT_EQ(fs.supervisor().verdict(), SupervisorVerdict::cut);
  EXPECT_NE(fs.mode(), FlightMode::flying);
  EXPECT_LE(steps, 1200);  // beyond 90 degrees, or 1 s beyond 60
  EXPECT_TRUE(fs.last_mix().rotor_speed.isZero());
  for (int k = 0; k < 3000 && fs.mode() != FlightMode::landed; ++k) fs.step(at(Vec3(0, 0, 1)));
  EXPECT_EQ(fs.mode(), FlightMode::landed);
}

// A sound vehicle never trips the supervisor: a hover and a brisk 1 m/s flight.
TEST(SupervisedFlightStack, ASoundVehicleFlyingItsSetpointsStaysNominal) {
  FlightStack fs(vehicle::crazyflie2());
  fs.reset_hover(Vec3(0, 0, 1));
  for (int k = 0; k < 8000; ++k) {
    Setpoint sp = at(Vec3(std::min(1.0 * 0.001 * k, 4.0), 0, 1));
    sp.velocity = Vec3(k < 4000 ? 1.0 : 0.0, 0, 0);
    fs.step(sp);
    ASSERT_EQ(fs.supervisor().verdict(), SupervisorVerdict::nominal) << k;
  }
  EXPECT_FALSE(fs.supervisor().degraded());
}

// All four rotors at 45 % of their thrust: hovering needs more than the position loop may ask. The
// vehicle is flagged degraded, sinks, and flies on; once the rotors are sound again it climbs back without
// a large overshoot. (That saturation does not wind the integrators up is
// FlightStack.ThrustSaturationDoesNotWindUpTheIntegrator's, test_flight_stack.cpp.)
TEST(SupervisedFlightStack, WeakRotorsAreFlaggedDegradedAndTheVehicleRecovers) {
  FlightStack fs(vehicle::crazyflie2());
  fs.reset_hover(Vec3(0, 0, 2));
  for (int k = 0; k < 500; ++k) fs.step(at(Vec3(0, 0, 2)));
  fs.set_rotor_efficiency(vehicle::RotorVector::Constant(0.45));
  for (int k = 0; k < 1500; ++k) fs.step(at(Vec3(0, 0, 2)));
  EXPECT_TRUE(fs.supervisor().degraded());
  EXPECT_EQ(fs.supervisor().verdict(), SupervisorVerdict::nominal);
  EXPECT_LT(fs.state().position.z(), 1.9);  // it could not hold its altitude
  fs.set_rotor_efficiency(vehicle::RotorVector::Ones());
  double highest = 0.0;
  for (int k = 0; k < 6000; ++k) {
    fs.step(at(Vec3(0, 0, 2)));
    highest = std::max(highest, fs.state().position.z());
  }
  EXPECT_LT(highest, 2.15);
  EXPECT_NEAR(fs.state().position.z(), 2.0, 0.02);
}

}  // namespace
}  // namespace ef::control
