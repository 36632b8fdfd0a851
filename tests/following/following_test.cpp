// Path follower and velocity profile against closed forms, brute force and a stand-in vehicle.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include "core/rng.hpp"
#include "individual/following/path_follower.hpp"
#include "individual/following/velocity_profile.hpp"

namespace ef::following {
namespace {

// A point with every digit, so that a failing draw can be rebuilt.
std::string text(const Vec3& p) { return fmt::format("({:.17g}, {:.17g}, {:.17g})", p[0], p[1], p[2]); }

// A random orthonormal frame, so that planar constructions are tested in every orientation.
Eigen::Matrix3d random_rotation(Rng& rng) {
  Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  return q.normalized().toRotationMatrix();
}

TEST(Circumradius, PointsOnAKnownCircleInAnyPlane) {
  Rng rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const double radius = rng.uniform(0.05, 20.0);
    const Eigen::Matrix3d frame = random_rotation(rng);
    const Vec3 centre(rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-5, 5));
    Vec3 p[3];
    for (auto& point : p) {
      const double angle = rng.uniform(0.0, 2.0 * std::numbers::pi);
      point = centre + frame * Vec3(radius * std::cos(angle), radius * std::sin(angle), 0.0);
    }
    SCOPED_TRACE(fmt::format("trial {}: radius {:.17g}, centre {}, points {}, {}, {}", trial, radius, text(centre),
                             text(p[0]), text(p[1]), text(p[2])));
    // Skip nearly degenerate draws (two angles almost equal).
    if ((p[0] - p[1]).norm() < 1e-3 * radius || (p[1] - p[2]).norm() < 1e-3 * radius ||
        (p[0] - p[2]).norm() < 1e-3 * radius)
      continue;
    EXPECT_NEAR(circumradius(p[0], p[1], p[2]), radius, 1e-6 * radius);
    const Vec3 curvature = circumcurvature(p[0], p[1], p[2]);
    const Vec3 expected = (centre - p[1]) / (radius * radius);
    EXPECT_LT((curvature - expected).norm(), 1e-6 / radius);
  }
}

TEST(Circumradius, RightTriangleIsHalfTheHypotenuse) {
  // Thales: the hypotenuse of a right triangle is a diameter of its circumcircle.
  EXPECT_NEAR(circumradius(Vec3(0, 0, 0), Vec3(3, 0, 0), Vec3(3, 4, 0)), 2.5, 1e-12);
}

TEST(Circumradius, CollinearAndCoincidentAreInfinite) {
  EXPECT_TRUE(std::isinf(circumradius(Vec3(0, 0, 1), Vec3(1, 1, 1), Vec3(3, 3, 1))));
  EXPECT_TRUE(std::isinf(circumradius(Vec3(0, 0, 0), Vec3(0, 0, 0), Vec3(1, 2, 3))));
  EXPECT_EQ(circumcurvature(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)), Vec3::Zero());
}

TEST(VelocityProfile, ValuesOfEquationSeven) {
  const ProfileConfig config{1.0, 0.3, 0.15};
  EXPECT_DOUBLE_EQ(velocity_profile(std::numeric_limits<double>::infinity(), config), 1.0);
  // r = 1: 0.3 + (0.7 - 0.15) = 0.85.
  EXPECT_NEAR(velocity_profile(1.0, config), 0.85, 1e-12);
  // c / r = v_max - v_min at r = 0.15 / 0.7: v_min from there on, never below it.
  EXPECT_NEAR(velocity_profile(0.15 / 0.7, config), 0.3, 1e-12);
  EXPECT_DOUBLE_EQ(velocity_profile(0.01, config), 0.3);
  double previous = 0.0;
  for (double r = 0.01; r < 100.0; r *= 1.1) {
    const double v = velocity_profile(r, config);
    EXPECT_GE(v, previous);  // slower in sharper turns
    EXPECT_GE(v, 0.3);
    EXPECT_LE(v, 1.0);
    previous = v;
  }
}

// The closed square of side 2 at z = 1, as the loader would deliver it.
PathSpec square_path(int laps) {
  PathSpec spec;
  spec.closed = true;
  spec.laps = laps;
  spec.polyline = {Vec3(0, 0, 1), Vec3(2, 0, 1), Vec3(2, 2, 1), Vec3(0, 2, 1)};
  return spec;
}

TEST(FlightPath, ClosedPathRunsItsLapsAndEndsAtTheStart) {
  const auto path = flight_path(square_path(2));
  ASSERT_EQ(path.size(), 9u);
  EXPECT_EQ(path.front(), path.back());
  EXPECT_EQ(path[4], path[0]);
  EXPECT_EQ(path[5], Vec3(2, 0, 1));
}

TEST(PathFollower, SpeedLimitsFollowTheProfileAndCanBrakeInTime) {
  // A circle of radius 0.5 sampled finely, entered from a long straight: the follower must already be at
  // the circle's speed when it gets there, and stopped at the end.
  std::vector<Vec3> points;
  for (int k = 0; k <= 20; ++k) points.emplace_back(-4.0 + 0.2 * k, -0.5, 1.0);
  for (int k = 1; k <= 60; ++k) {
    const double a = -std::numbers::pi / 2 + 2.0 * std::numbers::pi * k / 60.0;
    points.emplace_back(0.5 * std::cos(a), 0.5 * std::sin(a), 1.0);
  }
  FollowerConfig config;
  PathFollower follower(points, config);
  const auto& limits = follower.speed_limits();
  const auto& w = follower.waypoints();
  ASSERT_EQ(limits.size(), w.size());
  EXPECT_EQ(limits.back(), 0.0);
  const double circle_speed = velocity_profile(0.5, config.profile);
  for (std::size_t i = 0; i + 1 < w.size(); ++i) {
    const double len = (w[i + 1] - w[i]).norm();
    EXPECT_LE(limits[i] * limits[i], limits[i + 1] * limits[i + 1] + 2.0 * config.max_acceleration * len + 1e-9);
    if (i > 0) {
      EXPECT_LE(limits[i], velocity_profile(circumradius(w[i - 1], w[i], w[i + 1]), config.profile) + 1e-12);
    }
  }
  // The vertex where the straight meets the circle has r = inf on one side but must be at circle speed
  // or below within braking distance; far up the straight it is at full speed.
  EXPECT_LE(limits[21], circle_speed + 1e-9);
  EXPECT_NEAR(limits[2], 1.0, 1e-12);
}

TEST(PathFollower, SpeedsUpAtSpeedUpAndBrakesAtMaxAcceleration) {
  // A 6 m straight flown by a stand-in that is always where its set-point takes it: the set-point's speed
  // rises by speed_up dt a tick from hover (not max_acceleration), and falls no faster than braking at
  // max_acceleration allows before the end.
  FollowerConfig config;
  ASSERT_GT(config.speed_up, config.max_acceleration);
  const std::vector<Vec3> path = {Vec3(0, 0, 1), Vec3(6, 0, 1)};
  PathFollower follower(path, config);
  VehicleState state;
  state.position = path.front();
  const double dt = 0.01;
  double last = 0.0;
  for (int k = 1; k < 2000 && !follower.finished(); ++k) {
    state.time = dt * k;
    const Setpoint sp = follower.update(state);
    const double speed = sp.velocity.norm();
    const double left = (path.back() - state.position).norm();
    ASSERT_LE(speed, last + config.speed_up * dt + 1e-12) << "tick " << k;
    if (k <= 40) {
      EXPECT_NEAR(speed, std::min(1.0, (k - 1) * config.speed_up * dt), 1e-9) << "tick " << k;  // the first tick: dt = 0
    }
    ASSERT_LE(speed * speed, 2.0 * config.max_acceleration * left + 1e-9) << "tick " << k;
    state.position += sp.velocity * dt;
    last = speed;
  }
  EXPECT_TRUE(follower.finished());
}

TEST(PathFollower, SwitchesSegmentWhenTheDistanceLeftIsAtMostSwitchDistance) {
  FollowerConfig config;
  config.switch_distance = 0.1;
  const std::vector<Vec3> corner = {Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(1, 1, 1)};
  PathFollower follower(corner, config);
  VehicleState state;
  state.position = Vec3(0.5, 0.2, 1.0);
  follower.update(state);
  EXPECT_EQ(follower.segment(), 0u);
  state.time += 0.01;
  state.position = Vec3(1.0 - 0.1 - 1e-6, -0.3, 1.0);  // 0.1 + 1e-6 left: stays
  follower.update(state);
  EXPECT_EQ(follower.segment(), 0u);
  state.time += 0.01;
  state.position = Vec3(1.0 - 0.1 + 1e-6, 0.05, 1.0);  // just under 0.1 left: moves on
  follower.update(state);
  EXPECT_EQ(follower.segment(), 1u);
  EXPECT_FALSE(follower.finished());
  state.time += 0.01;
  state.position = Vec3(1.02, 0.95, 1.0);  // last segment, 0.05 left: holds the end
  const Setpoint hold = follower.update(state);
  EXPECT_TRUE(follower.finished());
  EXPECT_EQ(hold.position, corner.back());
  EXPECT_EQ(hold.velocity, Vec3::Zero());
}

TEST(PathFollower, PositionErrorIsNormalAndVelocityTangent) {
  Rng rng(11);
  const std::vector<Vec3> path = {Vec3(0, 0, 0), Vec3(3, 1, 0.5), Vec3(4, 4, 1)};
  FollowerConfig config;
  PathFollower follower(path, config);
  VehicleState state;
  for (int k = 0; k < 50; ++k) {
    state.time = 0.01 * k;
    state.position = Vec3(rng.uniform(0, 1.5), rng.uniform(-0.5, 1.0), rng.uniform(-0.5, 0.5));
    const Setpoint sp = follower.update(state);
    ASSERT_EQ(follower.segment(), 0u);
    const Vec3 b = (path[1] - path[0]).normalized();
    const Vec3 error = sp.position - state.position;
    EXPECT_NEAR(error.dot(b), 0.0, 1e-12);
    // eq. (6) by its own construction: distance from the point to the segment's line.
    const double line_distance = b.cross(state.position - path[0]).norm();
    EXPECT_NEAR(error.norm(), line_distance, 1e-12);
    EXPECT_NEAR(follower.segment_cross_track(state.position), line_distance, 1e-12);
    EXPECT_NEAR(sp.velocity.cross(b).norm(), 0.0, 1e-12);
    EXPECT_GE(sp.velocity.dot(b), 0.0);
  }
}

TEST(CrossTrackError, MatchesBruteForceOverTheWholePolyline) {
  Rng rng(5);
  std::vector<Vec3> polyline;
  for (int k = 0; k < 12; ++k) polyline.emplace_back(rng.uniform(0, 4), rng.uniform(0, 4), rng.uniform(0, 1));
  // Dense samples of every segment, the closing one included.
  std::vector<Vec3> samples;
  for (std::size_t i = 0; i < polyline.size(); ++i) {
    const Vec3& a = polyline[i];
    const Vec3& b = polyline[(i + 1) % polyline.size()];
    for (int s = 0; s <= 4000; ++s) samples.push_back(a + (b - a) * (s / 4000.0));
  }
  for (int trial = 0; trial < 40; ++trial) {
    const Vec3 p(rng.uniform(-1, 5), rng.uniform(-1, 5), rng.uniform(-1, 2));
    SCOPED_TRACE(fmt::format("trial {}: point {}", trial, text(p)));
    double brute = std::numeric_limits<double>::infinity();
    for (const auto& s : samples) brute = std::min(brute, (s - p).norm());
    const double exact = cross_track_error(polyline, true, p);
    EXPECT_LE(exact, brute + 1e-12);
    EXPECT_GE(exact, brute - 2e-3);  // sampling step is at most ~1.5 mm
  }
}

// A stand-in for the vehicle: a double integrator under a PD law on the set-point with an acceleration
// limit (what a position loop over a fast attitude loop does), stepped at 1 ms.
struct StandIn {
  Vec3 position, velocity = Vec3::Zero();
  void step(const Setpoint& sp, double dt) {
    Vec3 a = 6.0 * (sp.position - position) + 5.0 * (sp.velocity - velocity) + sp.acceleration;
    if (a.norm() > 3.5) a *= 3.5 / a.norm();
    velocity += a * dt;
    position += velocity * dt;
  }
};

TEST(PathFollower, FollowsACircleAndStopsAtTheEnd) {
  std::vector<Vec3> points;
  for (int k = 0; k <= 100; ++k) {
    const double a = 2.0 * std::numbers::pi * k / 100.0;
    points.emplace_back(1.0 * std::cos(a), 1.0 * std::sin(a), 1.0);
  }
  points.back() = points.front();
  points.pop_back();
  points.push_back(points.front());
  FollowerConfig config;
  PathFollower follower(points, config);
  StandIn vehicle{points.front()};
  double worst = 0.0, fastest = 0.0;
  VehicleState state;
  Setpoint held;
  for (int k = 0; k < 30000 && !(follower.finished() && vehicle.velocity.norm() < 1e-3); ++k) {
    state.time = 0.001 * k;
    state.position = vehicle.position;
    state.velocity = vehicle.velocity;
    if (k % 10 == 0) held = follower.update(state);  // the position loop's 100 Hz
    vehicle.step(held, 0.001);
    const double e = cross_track_error(points, false, vehicle.position);
    worst = std::max(worst, e);
    fastest = std::max(fastest, vehicle.velocity.norm());
  }
  EXPECT_TRUE(follower.finished());
  EXPECT_LT((vehicle.position - points.back()).norm(), 0.1);
  EXPECT_LT(worst, 0.05);
  // r = 1 gives 0.85 m/s on the circle.
  EXPECT_LT(fastest, velocity_profile(1.0, config.profile) + 0.05);
  EXPECT_GT(fastest, velocity_profile(1.0, config.profile) - 0.05);
}

// A UAV that overshot a sharp turn (past the end of the first segment, behind the start of the second):
// the follower must bring it back to the path and to the end, never send it on along the old direction.
// Before the fix it flew off at constant speed (the mission campaign's long seed 3: 11 m outside).
TEST(PathFollower, AnOvershootAtASharpTurnComesBackToThePath) {
  const std::vector<Vec3> path = {{2.14, -2.58, 1.0}, {2.03, -0.79, 1.0}, {2.30, -0.88, 1.0}};
  for (const Vec3& start : {Vec3(1.88, -0.45, 1.0), Vec3(2.0, -0.5, 1.0), Vec3(1.7, -0.3, 1.0)}) {
    FollowerConfig config;
    PathFollower follower(path, config);
    StandIn vehicle{start, Vec3(-0.05, 0.76, 0.0)};  // still moving along the first segment
    VehicleState state;
    Setpoint held;
    double farthest = 0.0;
    for (int k = 0; k < 30000 && !(follower.finished() && vehicle.velocity.norm() < 1e-3); ++k) {
      state.time = 0.001 * k;
      state.position = vehicle.position;
      state.velocity = vehicle.velocity;
      if (k % 10 == 0) held = follower.update(state);
      vehicle.step(held, 0.001);
      farthest = std::max(farthest, cross_track_error(path, false, vehicle.position));
    }
    EXPECT_TRUE(follower.finished()) << "from " << start.transpose();
    EXPECT_LT((vehicle.position - path.back()).norm(), 0.1) << "from " << start.transpose();
    EXPECT_LT(farthest, 1.0) << "from " << start.transpose();
  }
}

}  // namespace
}  // namespace ef::following
