// Attitude conventions of the quadcopter model (paper III-A): Z-Y-X (yaw-pitch-roll) Euler angles,
// body frame x forward, y left, z up; inertial frame z up.
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ef::vehicle {

// Roll phi, pitch theta, yaw psi (rad).
struct EulerZYX {
  double roll = 0.0;
  double pitch = 0.0;
  double yaw = 0.0;
};

// R = Rz(psi) Ry(theta) Rx(phi): body to inertial. This is the paper's R of III-A with the corrected
// row 2, column 1 entry c(theta) s(psi) (ERRATA note 1).
inline Eigen::Matrix3d rotation_zyx(double roll, double pitch, double yaw) {
  const double cf = std::cos(roll), sf = std::sin(roll);
  const double ct = std::cos(pitch), st = std::sin(pitch);
  const double cp = std::cos(yaw), sp = std::sin(yaw);
  Eigen::Matrix3d r;
  r << ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp,  //
      ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp,   //
      -st, sf * ct, cf * ct;
  return r;
}

inline Eigen::Matrix3d rotation_zyx(const EulerZYX& e) { return rotation_zyx(e.roll, e.pitch, e.yaw); }

// The inverse map of rotation_zyx for pitch in (-pi/2, pi/2). At gimbal lock (|pitch| = pi/2) roll is
// set to 0 and yaw carries the whole rotation about the vertical.
inline EulerZYX euler_zyx(const Eigen::Matrix3d& r) {
  EulerZYX e;
  const double s = std::clamp(-r(2, 0), -1.0, 1.0);
  e.pitch = std::asin(s);
  if (std::abs(s) < 1.0 - 1e-12) {
    e.roll = std::atan2(r(2, 1), r(2, 2));
    e.yaw = std::atan2(r(1, 0), r(0, 0));
  } else {
    e.roll = 0.0;
    e.yaw = std::atan2(-r(0, 1), r(1, 1));
  }
  return e;
}

// Wraps an angle to [-pi, pi).
inline double wrap_angle(double a) {
  constexpr double pi = 3.14159265358979323846;
  // Within the range fmod returns its argument, so its call is only made outside it (the same bits).
  if (const double b = a + pi; b >= 0.0 && b < 2.0 * pi) return b - pi;
  a = std::fmod(a + pi, 2.0 * pi);
  if (a < 0) a += 2.0 * pi;
  return a - pi;
}

}  // namespace ef::vehicle
