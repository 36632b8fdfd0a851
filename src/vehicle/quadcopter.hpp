// The quadcopter's rigid-body dynamics (paper III-A) with rotor speed limits and a first-order motor
// lag, integrated by classical fourth-order Runge-Kutta at a fixed step. Fixed-size state, no heap.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/messages.hpp"
#include "core/vec.hpp"
#include "vehicle/mixer.hpp"
#include "vehicle/model_id.hpp"
#include "vehicle/quadcopter_params.hpp"

namespace ef::vehicle {

struct QuadcopterLanes;

// The integrated state, flat: position xi (3), velocity (3), attitude quaternion (w, x, y, z) (4),
// body rates Omega (3), rotor speeds omega_i (4).
using QuadcopterStateVector = Eigen::Matrix<double, 17, 1>;

struct StateIndex {
  static constexpr int position = 0;
  static constexpr int velocity = 3;
  static constexpr int quaternion = 6;
  static constexpr int body_rates = 10;
  static constexpr int rotor_speed = 13;
  static constexpr int size = 17;
};

class Quadcopter {
 public:
  explicit Quadcopter(const QuadcopterParams& params);

  // Places the vehicle at rest (zero velocity and body rates) with the given attitude and rotor speeds.
  void reset(const Vec3& position, const Eigen::Matrix3d& attitude, const RotorVector& rotor_speed);
  // At rest, level, rotors at the exact hover speed sqrt(m g / (4 b)).
  void reset_hover(const Vec3& position, double yaw = 0.0);
  void set_velocity(const Vec3& velocity);
  void set_body_rates(const Vec3& body_rates);
  // The velocity of the air around the vehicle (wind, vehicle/wind.hpp), held over the following steps:
  // the drag acts on the velocity relative to it (scenario.md, "Faults"). Zero: still air.
  void set_air_velocity(const Vec3& air) { air_ = air; }
  const Vec3& air_velocity() const { return air_; }
  // A rotor fault (scenario.md, "Faults": failures of kind rotor): each rotor's thrust is its
  // efficiency times b omega^2 (1: sound, 0: lost). All 1: the model is unchanged to the last bit.
  void set_rotor_efficiency(const RotorVector& efficiency);
  const RotorVector& rotor_efficiency() const { return efficiency_; }

  // Advances by dt (s) with one RK4 step. The rotor speed command is clamped to
  // [min_rotor_speed, max_rotor_speed] and held over the step; the rotors follow it through the motor lag.
  void step(const RotorVector& rotor_speed_command, double dt);

  // The right-hand side of the model for a given (already clamped) rotor speed command:
  //   d xi/dt = v
  //   m dv/dt = -m g e_z + R e_z T - C (v - v_air)              (paper III-A, translational; v_air the wind)
  //   dq/dt = 1/2 q (x) (0, Omega)                             (R = R(q), renormalised each step)
  //   I dOmega/dt = -Omega x I Omega - G + tau                 (paper III-A, rotational)
  //   G = I_r (Omega x e_z) sum_i (-1)^(i+1) omega_i            (paper III-A, gyroscopic)
  //   d omega_i/dt = (omega_cmd_i - omega_i) / t_motor         (motor lag; omega_i = cmd if t_motor = 0)
  // with T and tau from the allocation of mixer.hpp.
  QuadcopterStateVector derivative(const QuadcopterStateVector& x, const RotorVector& rotor_speed_command) const;

  const QuadcopterStateVector& state_vector() const { return x_; }
  void set_state_vector(const QuadcopterStateVector& x);

  Vec3 position() const { return x_.segment<3>(StateIndex::position); }
  Vec3 velocity() const { return x_.segment<3>(StateIndex::velocity); }
  Eigen::Quaterniond quaternion() const;
  Eigen::Matrix3d attitude() const { return quaternion().toRotationMatrix(); }
  Vec3 body_rates() const { return x_.segment<3>(StateIndex::body_rates); }
  RotorVector rotor_speed() const { return x_.segment<4>(StateIndex::rotor_speed); }
  // The wrench (T, tau) the current rotor speeds produce.
  Wrench wrench() const { return wrench_of(rotor_speed()); }

  // What a measurement of this vehicle would report at `time`.
  VehicleState vehicle_state(double time) const;

  const QuadcopterParams& params() const { return params_; }
  const Mixer& mixer() const { return mixer_; }
  // model_id(params()): equal for vehicles of equal parameters.
  std::uint32_t model() const { return model_; }
  // Clamps a rotor speed command to the motor's range.
  RotorVector clamp_command(const RotorVector& rotor_speed_command) const;

 private:
  friend struct QuadcopterLanes;  // quadcopter_batch.cpp: reads the model's constants, writes x_
  friend struct LaneModel;
  QuadcopterParams params_;
  std::uint32_t model_ = 0;  // model_id(params_): copied with them
  Mixer mixer_;
  Vec3 air_ = Vec3::Zero();
  RotorVector efficiency_ = RotorVector::Ones();
  bool rotor_fault_ = false;
  Wrench wrench_of(const RotorVector& rotor_speed) const;
  Eigen::Vector3d inverse_inertia_;
  double inverse_mass_ = 0.0;
  double inverse_motor_time_constant_ = 0.0;
  RotorVector spin_;
  QuadcopterStateVector x_;
};

}  // namespace ef::vehicle
