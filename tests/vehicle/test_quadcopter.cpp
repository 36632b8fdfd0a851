// The quadcopter model (paper III-A) against closed forms, conservation laws and brute-force geometry.
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "vehicle/mixer.hpp"
#include "vehicle/quadcopter.hpp"
#include "vehicle/quadcopter_params.hpp"
#include "vehicle/rotation.hpp"

namespace ef::vehicle {
namespace {

constexpr double pi = 3.14159265358979323846;

TEST(Rotation, ZyxIsOrthonormalWithDetOneAndMatchesComposedAxisRotations) {
  Rng rng(7);
  for (int k = 0; k < 200; ++k) {
    const double roll = rng.uniform(-pi, pi), pitch = rng.uniform(-pi / 2, pi / 2), yaw = rng.uniform(-pi, pi);
    const Eigen::Matrix3d r = rotation_zyx(roll, pitch, yaw);
    EXPECT_LT((r * r.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
    // Independent construction: Rz(psi) Ry(theta) Rx(phi) from axis rotations.
    const Eigen::Matrix3d composed = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                      Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                                      Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                         .toRotationMatrix();
    EXPECT_LT((r - composed).norm(), 1e-12);
    const EulerZYX e = euler_zyx(r);
    EXPECT_LT((rotation_zyx(e) - r).norm(), 1e-9);
  }
}

// wrap_angle skips fmod inside its range: against the formula with fmod always, bit for bit, for angles
// inside, at and beyond the range's ends, and many turns away.
TEST(Rotation, WrapAngleIsTheFmodFormulaBitForBit) {
  constexpr double pi = 3.14159265358979323846;
  const auto formula = [](double a) {
    a = std::fmod(a + pi, 2.0 * pi);
    if (a < 0) a += 2.0 * pi;
    return a - pi;
  };
  std::vector<double> angles = {0.0, -0.0, pi, -pi, 2 * pi, -2 * pi, std::nextafter(pi, 0.0), std::nextafter(-pi, 0.0),
                                std::nextafter(pi, 4.0), std::nextafter(-pi, -4.0), 1e-300, -1e-300, 1e6, -1e6};
  Rng rng(8);
  for (int k = 0; k < 20000; ++k) angles.push_back(rng.uniform(-4.0 * pi, 4.0 * pi));
  int inside = 0;
  for (const double a : angles) {
    const double wrapped = vehicle::wrap_angle(a), expected = formula(a);
    ASSERT_EQ(std::bit_cast<std::uint64_t>(wrapped), std::bit_cast<std::uint64_t>(expected)) << "angle " << a;
    if (a >= -pi && a < pi) ++inside;
  }
  EXPECT_GT(inside, 4000);
}

TEST(Rotation, ErrataEntryRow2Column1IsCosThetaSinPsi) {
  const double pitch = 0.3, yaw = 1.1;
  EXPECT_NEAR(rotation_zyx(0.2, pitch, yaw)(1, 0), std::cos(pitch) * std::sin(yaw), 1e-15);
}

// Wrench by summing r_i x (f_i e_z) and the rotor drag reactions, rotor by rotor.
Wrench brute_force_wrench(const QuadcopterParams& p, const RotorVector& f) {
  const RotorGeometry g = rotor_geometry(p.layout, p.arm_length);
  Wrench u = Wrench::Zero();
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d r(g.position[i].x(), g.position[i].y(), 0.0);
    const Eigen::Vector3d tau = r.cross(Eigen::Vector3d(0, 0, f[i])) - g.spin[i] * p.yaw_torque_ratio * f[i] *
                                                                            Eigen::Vector3d::UnitZ();
    u[0] += f[i];
    u.tail<3>() += tau;
  }
  return u;
}

class MixerLayouts : public ::testing::TestWithParam<RotorLayout> {};

TEST_P(MixerLayouts, AllocationMatchesCrossProductsAndMixerInvertsIt) {
  const QuadcopterParams p = crazyflie2(GetParam());
  const Mixer mixer(p);
  Rng rng(11);
  const double f_max = p.thrust_coefficient * p.max_rotor_speed * p.max_rotor_speed;
  for (int k = 0; k < 500; ++k) {
    RotorVector f;
    for (int i = 0; i < 4; ++i) f[i] = rng.uniform(0.05, 0.95) * f_max;
    const Wrench u = mixer.wrench_from_thrusts(f);
    EXPECT_LT((u - brute_force_wrench(p, f)).cwiseAbs().maxCoeff(), 1e-15);
    // (tau, T) -> omega^2 -> (tau, T)
    const MixerOutput out = mixer.mix(u);
    EXPECT_FALSE(out.thrust_limited);
    EXPECT_FALSE(out.torque_limited);
    EXPECT_LT((mixer.wrench_from_speeds(out.rotor_speed) - u).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((out.rotor_speed.array().square() * p.thrust_coefficient - f.array()).abs().maxCoeff(), 1e-12);
  }
}

TEST_P(MixerLayouts, SaturationKeepsTorquesAndLowersThrust) {
  const QuadcopterParams p = crazyflie2(GetParam());
  const Mixer mixer(p);
  Wrench u;
  u << 1.2 * p.max_thrust(), 2e-4, -1e-4, 5e-6;  // more thrust than the rotors have
  const MixerOutput out = mixer.mix(u);
  EXPECT_TRUE(out.thrust_limited);
  EXPECT_FALSE(out.torque_limited);
  EXPECT_LT(out.achieved[0], u[0]);
  EXPECT_LT((out.achieved.tail<3>() - u.tail<3>()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LE(out.rotor_speed.maxCoeff(), p.max_rotor_speed * (1 + 1e-12));
  EXPECT_GE(out.rotor_speed.minCoeff(), p.min_rotor_speed);
}

INSTANTIATE_TEST_SUITE_P(Layouts, MixerLayouts, ::testing::Values(RotorLayout::x, RotorLayout::plus));

TEST(Mixer, PlusLayoutReproducesPrintedRollRowAndFlipsPitchRow) {
  // Paper III-A (plus layout): tau_x = d b (w2^2 - w4^2), tau_y printed as d b (w1^2 - w3^2) for z down.
  const QuadcopterParams p = crazyflie2(RotorLayout::plus);
  const Mixer mixer(p);
  const RotorVector w(1500, 1700, 1900, 2100);
  const Wrench u = mixer.wrench_from_speeds(w);
  const double b = p.thrust_coefficient, d = p.arm_length;
  EXPECT_NEAR(u[0], b * w.squaredNorm(), 1e-15);
  EXPECT_NEAR(u[1], d * b * (w[1] * w[1] - w[3] * w[3]), 1e-15);
  EXPECT_NEAR(u[2], -d * b * (w[0] * w[0] - w[2] * w[2]), 1e-15);
}

TEST(Mixer, XLayoutLeverArmIsArmOverRootTwo) {
  // Rigid-body torque of rotors placed independently of rotor_geometry: on the X's diagonals at the
  // arm's length from the centre (rotors 1 to 4 at -45, -135, 135 and 45 degrees), spinning
  // alternately. Each thrust's lever about the x and y axes is then arm * cos 45 = arm / sqrt 2.
  const QuadcopterParams p = crazyflie2(RotorLayout::x);
  const Mixer mixer(p);
  const double angle[4] = {-pi / 4, -3 * pi / 4, 3 * pi / 4, pi / 4};
  const double spin[4] = {1, -1, 1, -1};
  const RotorVector w(1500, 1700, 1900, 2100);
  Wrench expected = Wrench::Zero();
  for (int i = 0; i < 4; ++i) {
    const double f = p.thrust_coefficient * w[i] * w[i];
    const Eigen::Vector3d r(p.arm_length * std::cos(angle[i]), p.arm_length * std::sin(angle[i]), 0.0);
    expected[0] += f;
    expected.tail<3>() += r.cross(Eigen::Vector3d(0, 0, f)) - spin[i] * p.yaw_torque_ratio * f * Eigen::Vector3d::UnitZ();
  }
  const Wrench u = mixer.wrench_from_speeds(w);
  EXPECT_LT((u - expected).cwiseAbs().maxCoeff(), 1e-15 * expected.cwiseAbs().maxCoeff() + 1e-18)
      << "mixer " << u.transpose() << "\nrigid body " << expected.transpose();
  // The same in the closed form: left rotors (3, 4) one newton more than right (1, 2) give a roll
  // torque of 2 newtons times the per-axis lever arm.
  EXPECT_NEAR(mixer.wrench_from_thrusts(RotorVector(0, 0, 1, 1))[1], 2 * p.arm_length / std::sqrt(2.0), 1e-15);
}

QuadcopterParams ideal(QuadcopterParams p) {
  p.drag.setZero();
  p.rotor_inertia = 0.0;
  p.motor_time_constant = 0.0;
  return p;
}

TEST(Quadcopter, OpenLoopHoverAtClosedFormRotorSpeedDoesNotDrift) {
  const QuadcopterParams p = crazyflie2();
  Quadcopter quad(p);
  const Vec3 start(0.5, -0.2, 1.0);
  quad.reset_hover(start, 0.4);
  const double hover = std::sqrt(p.mass * 9.81 / (4.0 * 1.9e-8));  // sqrt(m g / (4 b))
  EXPECT_NEAR(quad.rotor_speed()[0], hover, 1e-9 * hover);
  EXPECT_NEAR(quad.wrench()[0], p.mass * p.gravity, 1e-12);
  for (int k = 0; k < 10000; ++k) quad.step(RotorVector::Constant(hover), 1e-3);
  EXPECT_LT((quad.position() - start).norm(), 1e-3);
  EXPECT_LT((quad.position() - start).norm(), 1e-9);  // exactly balanced: no drift at all
}

TEST(Quadcopter, FreeFallMatchesClosedFormWithAndWithoutDrag) {
  QuadcopterParams p = ideal(crazyflie2());
  {
    Quadcopter quad(p);
    quad.reset(Vec3(0, 0, 10), Eigen::Matrix3d::Identity(), RotorVector::Zero());
    quad.set_velocity(Vec3(1.0, 0, 2.0));
    for (int k = 0; k < 2000; ++k) quad.step(RotorVector::Zero(), 1e-3);
    const double t = 2.0;
    EXPECT_NEAR(quad.position().z(), 10 + 2.0 * t - 0.5 * 9.81 * t * t, 1e-9);
    EXPECT_NEAR(quad.position().x(), 1.0 * t, 1e-9);
  }
  {
    p.drag = Vec3(0.01, 0.02, 0.03);
    Quadcopter quad(p);
    quad.reset(Vec3(0, 0, 10), Eigen::Matrix3d::Identity(), RotorVector::Zero());
    quad.set_velocity(Vec3(1.0, 0, 0));
    for (int k = 0; k < 2000; ++k) quad.step(RotorVector::Zero(), 1e-3);
    const double t = 2.0, m = p.mass;
    // m v' = -m g - c v  =>  v(t) = -g m / c + (v0 + g m / c) e^{-c t / m}
    const double cz = p.drag.z(), vt = 9.81 * m / cz;
    EXPECT_NEAR(quad.velocity().z(), -vt + vt * std::exp(-cz * t / m), 1e-8);
    const double zt = 10 - vt * t + vt * m / cz * (1 - std::exp(-cz * t / m));
    EXPECT_NEAR(quad.position().z(), zt, 1e-8);
    EXPECT_NEAR(quad.velocity().x(), std::exp(-p.drag.x() * t / m), 1e-9);
  }
}

TEST(Quadcopter, PureTorqueResponsesMatchClosedForm) {
  const QuadcopterParams p = ideal(crazyflie2());
  Quadcopter quad(p);
  for (int axis = 0; axis < 3; ++axis) {
    Wrench u = Wrench::Zero();
    u[0] = p.mass * p.gravity;
    const double torque = axis == 2 ? 2e-6 : 1e-5;
    u[1 + axis] = torque;
    const MixerOutput mix = quad.mixer().mix(u);
    ASSERT_FALSE(mix.torque_limited);
    quad.reset(Vec3::Zero(), Eigen::Matrix3d::Identity(), mix.rotor_speed);
    const double t = 0.1;
    for (int k = 0; k < 100; ++k) quad.step(mix.rotor_speed, 1e-3);
    // Single-axis rotation from rest: Omega = tau t / I, angle = tau t^2 / (2 I).
    const double rate = torque * t / p.inertia[axis];
    const double angle = 0.5 * torque * t * t / p.inertia[axis];
    EXPECT_NEAR(quad.body_rates()[axis], rate, 1e-9 * (1 + rate));
    EXPECT_LT((quad.body_rates() - quad.body_rates()[axis] * Vec3::Unit(axis)).norm(), 1e-9);
    const Eigen::AngleAxisd aa(quad.attitude());
    EXPECT_NEAR(aa.angle(), angle, 1e-9);
    EXPECT_NEAR(std::abs(aa.axis()[axis]), 1.0, 1e-9);
  }
}

TEST(Quadcopter, TorqueFreeTumbleConservesEnergyMomentumAndOrthonormality) {
  QuadcopterParams p = ideal(crazyflie2());
  Quadcopter quad(p);
  quad.reset(Vec3(0, 0, 5), rotation_zyx(0.3, -0.2, 1.0), RotorVector::Zero());
  quad.set_velocity(Vec3(0.5, -1.0, 3.0));
  quad.set_body_rates(Vec3(6.0, -2.0, 3.0));  // not about a principal axis: the body tumbles
  auto energy = [&] {
    const Vec3 v = quad.velocity(), w = quad.body_rates();
    return 0.5 * p.mass * v.squaredNorm() + p.mass * p.gravity * quad.position().z() +
           0.5 * w.dot(p.inertia.cwiseProduct(w));
  };
  auto momentum = [&] { return Vec3(quad.attitude() * p.inertia.cwiseProduct(quad.body_rates())); };
  const double e0 = energy();
  const Vec3 l0 = momentum();
  for (int k = 0; k < 5000; ++k) {
    quad.step(RotorVector::Zero(), 1e-3);
    const Eigen::Matrix3d r = quad.attitude();
    ASSERT_LT((r * r.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    ASSERT_NEAR(r.determinant(), 1.0, 1e-12);
  }
  EXPECT_NEAR(energy(), e0, 1e-9 * std::abs(e0));
  EXPECT_LT((momentum() - l0).norm(), 1e-9 * l0.norm());
  EXPECT_GT((quad.body_rates() - Vec3(6.0, -2.0, 3.0)).norm(), 0.5);  // it did tumble
}

TEST(Quadcopter, GyroscopicTermConservesTotalAngularMomentumIncludingRotors) {
  // Diagonal rotors at equal speeds cancel roll and pitch torques; a vanishing yaw ratio removes the
  // yaw torque, so only the gyroscopic coupling G acts. Then R (I Omega + I_r sum s_i w_i e_z) is constant
  // only if G has the sign of the paper's (-1)^(i+1) spins.
  QuadcopterParams p = crazyflie2();
  p.drag.setZero();
  p.motor_time_constant = 0.0;
  p.yaw_torque_ratio = 1e-15;
  p.rotor_inertia = 2e-7;  // exaggerated (precession at ~24 rad/s) so that the coupling shows
  Quadcopter quad(p);
  const RotorVector w(2000, 1000, 2000, 1000);
  quad.reset(Vec3::Zero(), Eigen::Matrix3d::Identity(), w);
  quad.set_body_rates(Vec3(3.0, 0.0, 0.5));
  const double rotor_momentum = p.rotor_inertia * (w[0] - w[1] + w[2] - w[3]);
  auto total = [&] {
    return Vec3(quad.attitude() * (p.inertia.cwiseProduct(quad.body_rates()) + rotor_momentum * Vec3::UnitZ()));
  };
  const Vec3 l0 = total();
  const double e0 = 0.5 * quad.body_rates().dot(p.inertia.cwiseProduct(quad.body_rates()));
  for (int k = 0; k < 2000; ++k) quad.step(w, 1e-3);
  EXPECT_LT((total() - l0).norm(), 1e-8 * l0.norm());
  EXPECT_NEAR(0.5 * quad.body_rates().dot(p.inertia.cwiseProduct(quad.body_rates())), e0, 1e-8 * e0);
  EXPECT_GT(std::abs(quad.body_rates().y()), 0.1);  // the coupling moved the rates
}

TEST(Quadcopter, MotorLagIsFirstOrderAndRotorSpeedsStayWithinLimits) {
  const QuadcopterParams p = crazyflie2();
  Quadcopter quad(p);
  quad.reset(Vec3::Zero(), Eigen::Matrix3d::Identity(), RotorVector::Constant(1000));
  const double tm = p.motor_time_constant;
  const int n = static_cast<int>(std::lround(tm / 1e-4));
  for (int k = 0; k < n; ++k) quad.step(RotorVector::Constant(2000), 1e-4);
  EXPECT_NEAR(quad.rotor_speed()[0], 2000 + (1000 - 2000) * std::exp(-1.0), 1e-6);
  for (int k = 0; k < 3000; ++k) quad.step(RotorVector(9000, -50, 2000, 9000), 1e-3);
  EXPECT_LE(quad.rotor_speed().maxCoeff(), p.max_rotor_speed + 1e-9);
  EXPECT_GE(quad.rotor_speed().minCoeff(), p.min_rotor_speed - 1e-9);
}

TEST(Quadcopter, HalvingTheStepChangesAFiveSecondTrajectoryByLessThanAMillimetre) {
  const QuadcopterParams p = crazyflie2();
  auto fly = [&](double dt) {
    Quadcopter quad(p);
    quad.reset_hover(Vec3(0, 0, 1));
    Rng rng(3);
    RotorVector command = RotorVector::Constant(p.hover_rotor_speed());
    const int per_chunk = static_cast<int>(std::lround(0.01 / dt));
    for (int chunk = 0; chunk < 500; ++chunk) {  // a new command every 10 ms
      for (int i = 0; i < 4; ++i) command[i] = p.hover_rotor_speed() * (1.0 + 0.004 * (rng.uniform() - 0.5));
      for (int k = 0; k < per_chunk; ++k) quad.step(command, dt);
    }
    return quad.position();
  };
  const Vec3 coarse = fly(1e-3), fine = fly(5e-4);
  EXPECT_LT((coarse - fine).norm(), 1e-3);
  EXPECT_GT((coarse - Vec3(0, 0, 1)).norm(), 0.05);  // the inputs did move it
}

TEST(Params, Crazyflie2IsValidWithThrustMarginAcrossTheMassRange) {
  QuadcopterParams p = crazyflie2();
  EXPECT_NO_THROW(p.validate());
  EXPECT_NEAR(p.hover_rotor_speed(), std::sqrt(0.027 * 9.81 / (4 * 1.9e-8)), 1e-9);
  EXPECT_GT(p.max_thrust() / (p.mass * p.gravity), 1.7);
  p.mass = 0.034;  // the heaviest source (markers and decks)
  EXPECT_GT(p.max_thrust() / (p.mass * p.gravity), 1.4);
  p.mass = 0.06;
  EXPECT_THROW(p.validate(), InputError);
  EXPECT_THROW(model_by_name("crazyflie3", RotorLayout::x), InputError);
  EXPECT_EQ(model_by_name("crazyflie2", RotorLayout::plus).layout, RotorLayout::plus);
}

}  // namespace
}  // namespace ef::vehicle
