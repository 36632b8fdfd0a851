// The rotor allocation of paper III-A and its inverse, the mixer, for both rotor layouts (ERRATA note 3).
//
// The wrench u = (T, tau_x, tau_y, tau_z) is linear in the rotor thrusts f_i = b omega_i^2:
//   T   = sum f_i                                           (paper: T = b sum omega_i^2)
//   tau = sum r_i x (f_i e_z)  -  sum spin_i k_tau f_i e_z   (lever arms, then rotor drag reaction)
// so tau_x = sum y_i f_i, tau_y = -sum x_i f_i, tau_z = -k_tau sum spin_i f_i. For the plus layout this
// reproduces the printed tau_x; the printed tau_y has the opposite sign (it fits a z-down body frame) and
// the printed tau_z pairs rotors (1,2) against (3,4), which contradicts the paper's own spin signs in G.
// Both are derived here from the geometry instead of copied.
#pragma once

#include <array>

#include <Eigen/Core>

#include "vehicle/quadcopter_params.hpp"

namespace ef::vehicle {

using Wrench = Eigen::Vector4d;        // (T, tau_x, tau_y, tau_z): N, N m (body frame)
using RotorVector = Eigen::Vector4d;   // one value per rotor, rotor 1 first

// Result of mixing: rotor speed commands and what the limits did to the request.
struct MixerOutput {
  RotorVector rotor_speed = RotorVector::Zero();  // commanded omega_i (rad/s), within the limits
  Wrench achieved = Wrench::Zero();               // the wrench these speeds produce
  bool thrust_limited = false;                    // collective thrust differs from the request
  bool torque_limited = false;                    // some torque component differs from the request
};

class Mixer {
 public:
  explicit Mixer(const QuadcopterParams& params);

  // u = A f (the allocation above); f_i are rotor thrusts (N).
  Wrench wrench_from_thrusts(const RotorVector& thrusts) const { return allocation_ * thrusts; }
  Wrench wrench_from_speeds(const RotorVector& rotor_speed) const;
  // f = A^-1 u, with no limits (may be negative).
  RotorVector thrusts_for(const Wrench& wrench) const { return inverse_ * wrench; }

  // The rotor speeds for a wrench request, within [omega_min, omega_max]. When the request does not fit,
  // torques keep priority over collective thrust (a common shift of all rotor thrusts changes T only);
  // only when the torque request alone exceeds the range are individual rotors clipped.
  MixerOutput mix(const Wrench& wrench) const;

  const Eigen::Matrix4d& allocation() const { return allocation_; }
  const Eigen::Matrix4d& inverse() const { return inverse_; }
  double thrust_coefficient() const { return thrust_coefficient_; }
  double min_thrust() const { return min_thrust_; }  // per rotor
  double max_thrust() const { return max_thrust_; }

 private:
  Eigen::Matrix4d allocation_;
  Eigen::Matrix4d inverse_;
  double thrust_coefficient_;
  double min_thrust_;  // per rotor, b omega_min^2
  double max_thrust_;  // per rotor, b omega_max^2
};

}  // namespace ef::vehicle
