// Path following (III-C-2): segment switching, cross-track correction, look-ahead velocity profile.
#include "individual/following/path_follower.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <utility>

namespace ef::following {

namespace {
constexpr double kDuplicate = 1e-9;  // points closer than this are one point

void push_distinct(std::vector<Vec3>& out, const Vec3& p) {
  if (out.empty() || (out.back() - p).norm() > kDuplicate) out.push_back(p);
}

double point_segment_distance(const Vec3& a, const Vec3& b, const Vec3& p) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}
}  // namespace

FollowerConfig follower_config(const VehicleConfig& vehicle) {
  FollowerConfig config;
  config.profile.max_speed = vehicle.max_speed;
  config.profile.min_speed = vehicle.min_speed;
  config.profile.curvature_gain = vehicle.curvature_gain;
  config.switch_distance = vehicle.switch_distance;
  return config;
}

std::vector<Vec3> flight_path(const PathSpec& path) {
  // The loader already orders the polyline for flight (start point first, reversed if asked).
  std::vector<Vec3> out;
  if (path.polyline.empty()) return out;
  if (!path.closed) {
    for (const auto& p : path.polyline) push_distinct(out, p);
    return out;
  }
  const int laps = std::max(1, path.laps);
  for (int lap = 0; lap < laps; ++lap)
    for (const auto& p : path.polyline) push_distinct(out, p);
  push_distinct(out, path.polyline.front());  // a closed path ends where it started
  return out;
}

double cross_track_error(std::span<const Vec3> polyline, bool closed, const Vec3& p) {
  assert(!polyline.empty());
  if (polyline.size() == 1) return (polyline[0] - p).norm();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < polyline.size(); ++i)
    best = std::min(best, point_segment_distance(polyline[i], polyline[i + 1], p));
  if (closed) best = std::min(best, point_segment_distance(polyline.back(), polyline.front(), p));
  return best;
}

PathFollower::PathFollower(std::vector<Vec3> waypoints, FollowerConfig config) : config_(config) {
  for (const auto& p : waypoints) push_distinct(waypoints_, p);
  assert(!waypoints_.empty());
  assert(config_.max_acceleration > 0.0 && config_.speed_up > 0.0 && config_.switch_distance >= 0.0);
  const std::size_t n = waypoints_.size();
  speed_limits_.assign(n, config_.profile.max_speed);
  curvature_.assign(n, Vec3::Zero());
  for (std::size_t i = 1; i + 1 < n; ++i) {
    // eq. (7): each interior waypoint's speed from the circle through it and its two neighbours.
    const double r = circumradius(waypoints_[i - 1], waypoints_[i], waypoints_[i + 1]);
    speed_limits_[i] = velocity_profile(r, config_.profile);
    curvature_[i] = circumcurvature(waypoints_[i - 1], waypoints_[i], waypoints_[i + 1]);
  }
  speed_limits_[n - 1] = 0.0;  // stop at the end of the path
  // Look ahead: v_i <= sqrt(v_{i+1}^2 + 2 a L_i), so the vehicle can brake in time for every waypoint.
  for (std::size_t i = n - 1; i-- > 0;) {
    const double len = (waypoints_[i + 1] - waypoints_[i]).norm();
    speed_limits_[i] = std::min(speed_limits_[i],
                                std::sqrt(speed_limits_[i + 1] * speed_limits_[i + 1] + 2.0 * config_.max_acceleration * len));
  }
  if (n == 1) finished_ = true;
}

Vec3 PathFollower::tangent(std::size_t i) const {
  return (waypoints_[i + 1] - waypoints_[i]).normalized();  // distinct points: never zero
}

double PathFollower::remaining(std::size_t i, const Vec3& p) const {
  return tangent(i).dot(waypoints_[i + 1] - p);  // c_error = ||x_i - x(t)|| along b (ERRATA note 5)
}

double PathFollower::segment_cross_track(const Vec3& p) const {
  if (waypoints_.size() == 1) return (waypoints_[0] - p).norm();
  const std::size_t i = std::min(segment_, waypoints_.size() - 2);
  const Vec3 b = tangent(i);
  const Vec3 error = waypoints_[i] - p;
  return (error - b * b.dot(error)).norm();  // eq. (6): normal component of the position error
}

Setpoint PathFollower::update(const VehicleState& state) {
  const Vec3& p = state.position;
  assert(p.allFinite());
  const double dt = started_ ? std::max(0.0, state.time - last_time_) : 0.0;
  started_ = true;
  last_time_ = state.time;

  Setpoint sp;
  const std::size_t last = waypoints_.size() >= 2 ? waypoints_.size() - 2 : 0;
  if (!finished_) {
    while (segment_ < last && remaining(segment_, p) <= config_.switch_distance) ++segment_;
    if (remaining(last, p) <= config_.switch_distance && segment_ == last) finished_ = true;
  }
  if (finished_) {
    // Hold the end point: plain position control there.
    sp.position = waypoints_.back();
    last_speed_ = 0.0;
    return sp;
  }
  const std::size_t i = segment_;
  const Vec3 b = tangent(i);
  const double rem = remaining(i, p);
  const double len = (waypoints_[i + 1] - waypoints_[i]).norm();
  // Position set-point: the foot of the normal from the vehicle onto the segment's line, so that the
  // position loop corrects only the cross-track error of eq. (6).
  sp.position = waypoints_[i] + b * b.dot(p - waypoints_[i]);
  double speed = std::min(speed_limits_[i], std::sqrt(speed_limits_[i + 1] * speed_limits_[i + 1] +
                                                      2.0 * config_.max_acceleration * std::max(rem, 0.0)));
  speed = std::min(speed, last_speed_ + config_.speed_up * dt);  // from hover, at speed_up
  speed = std::max(speed, 0.0);
  last_speed_ = speed;
  // "The desired velocity is defined in the tangent direction of the path": the tangent where the vehicle
  // is, i.e. of the segment nearest to it. With segments shorter than c_error the current segment lies
  // ahead, and its own tangent would pull the vehicle inside every turn.
  std::size_t local = i;
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t k = i >= 4 ? i - 4 : 0; k <= i; ++k) {
    // A segment behind the current one counts only while the vehicle is alongside it: one the vehicle
    // has passed the end of would send it on along its old direction, away from the path (a runaway
    // found by the mission campaign: a UAV that overshot a turn flew off at constant speed).
    if (k < i && tangent(k).dot(p - waypoints_[k + 1]) >= 0.0) continue;
    const double d = point_segment_distance(waypoints_[k], waypoints_[k + 1], p);
    if (d < nearest) {
      nearest = d;
      local = k;
    }
  }
  sp.velocity = tangent(local) * speed;
  if (config_.curvature_feedforward) {
    const double f = std::clamp(1.0 - rem / len, 0.0, 1.0);
    const Vec3 curvature = (1.0 - f) * curvature_[i] + f * curvature_[i + 1];
    sp.acceleration = speed * speed * curvature;
  }
  assert(sp.position.allFinite() && sp.velocity.allFinite() && sp.acceleration.allFinite());
  return sp;
}

}  // namespace ef::following
