// Rotor geometry of both layouts and the built-in vehicle models.
#include "vehicle/quadcopter_params.hpp"

#include <cmath>
#include <string>

#include <fmt/format.h>

#include "core/error.hpp"

namespace ef::vehicle {

RotorGeometry rotor_geometry(RotorLayout layout, double arm_length) {
  RotorGeometry g;
  if (layout == RotorLayout::x) {
    const double a = arm_length / std::sqrt(2.0);  // per-axis lever arm of the X layout
    g.position = {Eigen::Vector2d(a, -a), Eigen::Vector2d(-a, -a), Eigen::Vector2d(-a, a), Eigen::Vector2d(a, a)};
  } else {
    const double d = arm_length;
    g.position = {Eigen::Vector2d(d, 0), Eigen::Vector2d(0, d), Eigen::Vector2d(-d, 0), Eigen::Vector2d(0, -d)};
  }
  // (-1)^(i+1) for i = 1..4, the paper's sign in G.
  g.spin = {1.0, -1.0, 1.0, -1.0};
  return g;
}

double QuadcopterParams::hover_rotor_speed() const {
  return std::sqrt(mass * gravity / (4.0 * thrust_coefficient));
}

double QuadcopterParams::max_thrust() const { return 4.0 * thrust_coefficient * max_rotor_speed * max_rotor_speed; }

void QuadcopterParams::validate() const {
  auto fail = [this](const char* field, const std::string& why) {
    throw ModelError(fmt::format("vehicle.model '{}': {}: {}", name, field, why));
  };
  auto finite = [](double v) { return std::isfinite(v); };
  if (!(finite(mass) && mass > 0)) fail("mass", "must be a positive number of kg");
  for (int k = 0; k < 3; ++k)
    if (!(finite(inertia[k]) && inertia[k] > 0)) fail("inertia", "each diagonal entry must be positive");
  if (!(finite(arm_length) && arm_length > 0)) fail("arm_length", "must be positive");
  if (!(finite(thrust_coefficient) && thrust_coefficient > 0)) fail("thrust_coefficient", "must be positive");
  if (!(finite(yaw_torque_ratio) && yaw_torque_ratio > 0))
    fail("yaw_torque_ratio", "must be positive (yaw is controlled through rotor drag)");
  if (!(finite(rotor_inertia) && rotor_inertia >= 0)) fail("rotor_inertia", "must be >= 0");
  if (!(finite(min_rotor_speed) && min_rotor_speed >= 0)) fail("min_rotor_speed", "must be >= 0");
  if (!(finite(max_rotor_speed) && max_rotor_speed > min_rotor_speed))
    fail("max_rotor_speed", "must exceed min_rotor_speed");
  if (!(finite(motor_time_constant) && motor_time_constant >= 0)) fail("motor_time_constant", "must be >= 0");
  for (int k = 0; k < 3; ++k)
    if (!(finite(drag[k]) && drag[k] >= 0)) fail("drag", "each diagonal entry must be >= 0");
  if (!(finite(gravity) && gravity > 0)) fail("gravity", "must be positive");
  if (!(max_thrust() > mass * gravity))
    fail("max_rotor_speed", fmt::format("largest thrust {:.4g} N cannot lift the weight {:.4g} N", max_thrust(),
                                        mass * gravity));
}

QuadcopterParams crazyflie2(RotorLayout layout) {
  QuadcopterParams p;
  p.name = "crazyflie2";
  // Mass: 0.027 kg, the bare Crazyflie 2.0 with its stock battery (Bitcraze datasheet; Foerster 2015,
  // the mass at which the inertia and thrust maps below were identified). Sources range to 0.034 kg
  // (Crazyswarm2 simulator, with markers and decks); docs/crazyflie2.md shows the margin at both ends.
  p.mass = 0.027;
  // Inertia: Foerster, "System Identification of the Crazyflie 2.0 Nano Quadrocopter", BSc thesis,
  // ETH Zurich 2015, ch. 2 (identified by pendulum swinging).
  p.inertia = Eigen::Vector3d(1.657e-5, 1.666e-5, 2.926e-5);
  // Arm: 0.046 m motor axis to centre (Bitcraze mechanical drawing), 0.0325 m per axis in the X layout.
  p.arm_length = 0.046;
  // Thrust coefficient b = 1.9e-8 N/(rad/s)^2: Foerster's static thrust and rotor-speed maps evaluated
  // around hover. (gym-pybullet-drones' 2.88e-8 and CrazyS' 1.28e-8 disagree with those maps.)
  p.thrust_coefficient = 1.9e-8;
  // Yaw drag torque per unit thrust: 0.006 m (Foerster's torque map; the Crazyflie firmware's value).
  p.yaw_torque_ratio = 0.006;
  // Rotor + bell inertia about the rotor axis: 2.3e-8 kg m^2 (estimate for the 45 mm propeller and
  // 7x16 mm coreless motor, as used in the Crazyflie Gazebo models).
  p.rotor_inertia = 2.3e-8;
  // Rotor speed range: motors can stop; 2500 rad/s at full PWM (Bitcraze's RPM measurements,
  // ~24000 rpm), i.e. 0.119 N per rotor with b above: thrust-to-weight 1.79 at 0.027 kg.
  p.min_rotor_speed = 0.0;
  p.max_rotor_speed = 2500.0;
  // Motor lag: 0.07 s, the low end of identified first-order time constants (0.07-0.15 s); the 0.0125 s
  // of Gazebo models is a generic default. The controller is checked to stay stable at 0.15 s.
  p.motor_time_constant = 0.07;
  // Drag C: Foerster identified a force linear in air speed and in the sum of rotor speeds,
  // K = diag(9.1785e-7, 9.1785e-7, 10.311e-7) kg/rad; at hover (sum omega = 4 x 1867 rad/s) this gives
  // C = diag(6.9e-3, 6.9e-3, 7.7e-3) kg/s, the constant diagonal C of the paper's model.
  p.drag = Eigen::Vector3d(6.9e-3, 6.9e-3, 7.7e-3);
  p.gravity = 9.81;
  p.layout = layout;
  return p;
}

QuadcopterParams model_by_name(const std::string& name, RotorLayout layout) {
  if (name == "crazyflie2") return crazyflie2(layout);
  throw ModelError(fmt::format("vehicle.model: unknown model '{}' (known: crazyflie2)", name));
}

}  // namespace ef::vehicle
