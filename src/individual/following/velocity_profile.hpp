// The curvature-dependent velocity profile of the paper's path follower (III-C-2, eq. (7),
// read as in paper/ERRATA.md note 4): the sharper the turn, the slower the desired speed.
#pragma once

#include "core/vec.hpp"

namespace ef::following {

// Speeds (m/s) and the curvature gain c of the profile.
struct ProfileConfig {
  double max_speed = 1.0;        // v_max: speed on a straight line
  double min_speed = 0.3;        // v_min: speed in the sharpest turns
  double curvature_gain = 0.15;  // c (m^2/s)
};

// Radius of the circle through three points (eq. (7): the circumcircle of three consecutive waypoints).
// The three points span a plane, so the 2-D determinant of the paper generalises to 3-D as
// r = |ab| |bc| |ca| / (2 |ab x ac|). Collinear points, and two coinciding points, give +infinity.
double circumradius(const Vec3& a, const Vec3& b, const Vec3& c);

// Curvature vector of that circle at b: direction from b to the circle's centre, length 1/r.
// Zero where the radius is infinite.
Vec3 circumcurvature(const Vec3& a, const Vec3& b, const Vec3& c);

// eq. (7) with ERRATA note 4: v_des(r) = v_min + max(0, (v_max - v_min) - c / r), r = inf on straight lines.
double velocity_profile(double radius, const ProfileConfig& config);

}  // namespace ef::following
