// The waiting-time breakdown (src/sim/wait_breakdown.hpp) against flights built by hand whose parts are
// known in closed form, and on a real mission: the parts sum to the wait, and recording changes nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "scenario/load_scenario.hpp"
#include "sim/mission.hpp"
#include "sim/wait_breakdown.hpp"

using namespace ef;
using namespace ef::sim;

namespace {

// The rest-to-rest profile written out on its own (not with the code under test): over length L with
// speed limit v and acceleration a, the distance covered after time t, and the time to cover s.
struct Profile {
  double L, v, a;
  double ramp_time() const { return std::min(v / a, std::sqrt(L / a)); }
  double peak() const { return a * ramp_time(); }
  double total() const { return 2.0 * ramp_time() + std::max(0.0, L - peak() * ramp_time()) / v; }
  double time_at(double s) const {
    const double tr = ramp_time(), dr = 0.5 * a * tr * tr;
    if (s <= dr) return std::sqrt(2.0 * s / a);
    if (s >= L - dr) return total() - std::sqrt(2.0 * (L - s) / a);
    return tr + (s - dr) / v;
  }
  double distance_at(double t) const {
    const double tr = ramp_time(), dr = 0.5 * a * tr * tr, T = total();
    if (t <= tr) return 0.5 * a * t * t;
    if (t >= T - tr) return L - 0.5 * a * (T - t) * (T - t);
    return dr + v * (t - tr);
  }
};

Vec3 along(const std::vector<Vec3>& path, double s) {
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const double len = (path[i + 1] - path[i]).norm();
    if (s <= len || i + 2 == path.size()) return path[i] + (path[i + 1] - path[i]) * (std::min(s, len) / len);
    s -= len;
  }
  return path.back();
}

WaitModel test_model() {
  WaitModel m;
  m.max_speed = 1.0;
  m.airframe_acceleration = 4.0;
  m.follower_acceleration = 1.0;
  m.arrival_radius = 0.1;
  m.approach_radius = 0.3;
  return m;
}

}  // namespace

TEST(WaitBreakdown, RestToRestMatchesTheClosedForm) {
  // Trapezoidal: 5 m at 1 m/s with 1 m/s^2 takes 5 + 1 s; triangular: 0.5 m never reaches 1 m/s.
  EXPECT_NEAR(rest_to_rest_time(5.0, 1.0, 1.0), 6.0, 1e-12);
  EXPECT_NEAR(rest_to_rest_time(0.5, 1.0, 1.0), 2.0 * std::sqrt(0.5), 1e-12);
  EXPECT_EQ(rest_to_rest_time(0.0, 1.0, 1.0), 0.0);
  for (double L : {0.3, 0.9, 1.0, 2.5, 7.0})
    for (double a : {0.7, 1.0, 3.6}) {
      const Profile p{L, 1.0, a};
      EXPECT_NEAR(rest_to_rest_time(L, 1.0, a), p.total(), 1e-12) << L << " " << a;
      for (double f : {0.0, 0.1, 0.37, 0.5, 0.81, 1.0})
        EXPECT_NEAR(rest_to_rest_time_at(f * L, L, 1.0, a), p.time_at(f * L), 1e-12) << L << " " << a << " " << f;
    }
}

// Speeding up faster than braking (the path follower's profile), against the motion itself stepped in
// time: speed = min(v, speed + a' dt, the speed from which braking at a stops at L).
TEST(WaitBreakdown, RestToRestSpeedingUpFasterMatchesTheSteppedMotion) {
  for (double L : {0.2, 0.9, 1.5, 4.0})
    for (double up : {1.0, 2.0, 3.5}) {
      const double v = 1.0, brake = 1.0, dt = 1e-6;
      double s = 0.0, speed = 0.0, t = 0.0;
      std::vector<std::pair<double, double>> marks;  // (progress, time) at fractions of L
      std::vector<double> fractions{0.1, 0.37, 0.5, 0.81, 0.99};
      std::size_t next = 0;
      while (s < L && t < 100.0) {
        const double cap = std::sqrt(std::max(0.0, 2.0 * brake * (L - s)));
        speed = std::min({v, speed + up * dt, std::max(cap, brake * dt)});
        s += speed * dt;
        t += dt;
        while (next < fractions.size() && s >= fractions[next] * L) marks.emplace_back(fractions[next++] * L, t);
      }
      EXPECT_NEAR(rest_to_rest_time(L, v, up, brake), t, 2e-3) << L << " " << up;
      for (const auto& [at, when] : marks) EXPECT_NEAR(rest_to_rest_time_at(at, L, v, up, brake), when, 2e-3) << L << " " << up << " " << at;
    }
  // Equal accelerations: the symmetric profile, bit for bit.
  EXPECT_EQ(rest_to_rest_time(2.5, 1.0, 1.0, 1.0), rest_to_rest_time(2.5, 1.0, 1.0));
  EXPECT_EQ(rest_to_rest_time_at(0.7, 2.5, 1.0, 1.0, 1.0), rest_to_rest_time_at(0.7, 2.5, 1.0, 1.0));
}

TEST(WaitBreakdown, PathProgressIsTheArcLengthOfTheNearestPoint) {
  const std::vector<Vec3> path{Vec3(0, 0, 1), Vec3(2, 0, 1), Vec3(2, 3, 1)};
  EXPECT_NEAR(path_progress(path, Vec3(1.0, 0.2, 1)), 1.0, 1e-12);
  EXPECT_NEAR(path_progress(path, Vec3(2.3, 1.5, 1)), 3.5, 1e-12);
  EXPECT_NEAR(path_progress(path, Vec3(-1, 0, 1)), 0.0, 1e-12);
  EXPECT_NEAR(path_progress(path, Vec3(2, 9, 1)), 5.0, 1e-12);
}

// A flight built from the model itself: the planned path (a detour through a corner) flown exactly on
// the follower's rest-to-rest profile, with three pauses of known length. The parts come out in closed
// form: the pause at 1 m with the filter off is remainder, the one at 3 m with the filter on is
// avoidance, and the one 0.2 m from the slot is final approach.
TEST(WaitBreakdown, AHandBuiltFlightGivesItsPartsInClosedForm) {
  const WaitModel model = test_model();
  const Vec3 start(0, 0, 1), corner(2, 1.5, 1), slot(4, 0, 1);
  const std::vector<Vec3> path{start, corner, slot};
  const double L = 5.0, D = 4.0;  // 2 x 2.5 m along the path, 4 m straight
  const Profile follower{L, 1.0, 1.0}, airframe{L, 1.0, 4.0};
  const double event_time = 10.0, dispatched = 10.3;
  const double pause_remainder = 0.25, pause_filtered = 0.5, pause_approach = 0.7;
  const double s_remainder = 1.0, s_filtered = 3.0, s_approach = L - 0.2;
  const double arrive = L - model.arrival_radius, approach = L - model.approach_radius;

  Flight f;
  f.event = 0;
  f.vehicle = 2;
  f.dispatched = dispatched;
  f.start = start;
  f.slot = slot;
  f.path = path;
  // Samples every 20 ms of model time, plus one at each pause (and one more at its end, with the filter
  // on in the pauses at 3 m and near the slot) and one just inside approach_radius, so that no sample
  // interval straddles a boundary. Real time = dispatch + model time + the pauses already passed.
  struct Pause {
    double model_time, length, filtered;
  };
  const std::vector<Pause> pauses{{follower.time_at(s_remainder), pause_remainder, 0.0},
                                  {follower.time_at(s_filtered), pause_filtered, 1.0},
                                  {follower.time_at(s_approach), pause_approach, 1.0}};
  auto real = [&](double model_time) {
    double t = dispatched + model_time;
    for (const Pause& p : pauses)
      if (p.model_time < model_time - 1e-12) t += p.length;
    return t;
  };
  const double t_arrive = follower.time_at(arrive);
  std::vector<double> times{follower.time_at(approach + 1e-12)};
  for (double t = 0.02; t < t_arrive; t += 0.02) times.push_back(t);
  for (const Pause& p : pauses) times.push_back(p.model_time);
  std::sort(times.begin(), times.end());
  for (double t : times) {
    const Vec3 at = along(path, follower.distance_at(t));
    f.samples.push_back({real(t), at, 0.0});
    for (const Pause& p : pauses)
      if (p.model_time == t) f.samples.push_back({real(t) + p.length, at, p.filtered});
  }
  const double arrival_time = real(t_arrive);
  f.arrived = arrival_time;
  const double wait = arrival_time - event_time;

  const WaitParts parts = break_down_wait(event_time, wait, f, model);
  const double tau_air = airframe.time_at(arrive), tau_follower = follower.time_at(arrive);
  EXPECT_NEAR(parts.queued, dispatched - event_time, 1e-9);
  EXPECT_NEAR(parts.straight, D / 1.0, 1e-9);
  EXPECT_NEAR(parts.detour, (L - D) / 1.0, 1e-9);
  EXPECT_NEAR(parts.acceleration, tau_air - L / 1.0, 1e-9);
  EXPECT_NEAR(parts.follower_acceleration, tau_follower - tau_air, 1e-9);
  EXPECT_NEAR(parts.avoidance, pause_filtered, 1e-9);
  EXPECT_NEAR(parts.final_approach, pause_approach, 1e-9);
  EXPECT_NEAR(parts.remainder, pause_remainder, 1e-9);
  EXPECT_NEAR(parts.approach_filtered, pause_approach, 1e-9);
  EXPECT_NEAR(parts.sum(), wait, 1e-12);

  // The same flight through the whole-mission entry point, with an earlier flight of the same event
  // (the first UAV to arrive) that must not be taken for the m-th, and an event without any flight.
  Flight first = f;
  first.vehicle = 1;
  first.arrived = arrival_time - 1.0;
  const std::vector<EventWait> events{{0, event_time, wait}, {1, 50.0, 3.0}, {2, 60.0, std::nullopt}};
  const WaitBreakdown all = break_down_waits(events, {first, f}, model);
  EXPECT_EQ(all.events, 1);
  EXPECT_EQ(all.missing, 1);
  EXPECT_NEAR(all.mean_waiting_time, wait, 1e-12);
  EXPECT_NEAR(all.mean.final_approach, pause_approach, 1e-9);
  EXPECT_NEAR(all.mean.sum(), all.mean_waiting_time, 1e-12);
}

// Whatever the flight looks like (random wanderings, filter shares, samples), the parts sum to the wait.
TEST(WaitBreakdown, ThePartsAlwaysSumToTheWait) {
  const WaitModel model = test_model();
  for (unsigned seed = 1; seed <= 200; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-3.0, 3.0), share(0.0, 1.0), dt(0.001, 0.05);
    Flight f;
    f.event = 0;
    f.dispatched = 5.0 + share(rng);
    f.start = Vec3(u(rng), u(rng), 1.0);
    f.slot = Vec3(u(rng), u(rng), 1.0);
    f.path = {f.start, Vec3(u(rng), u(rng), 1.0), f.slot};
    double t = f.dispatched;
    Vec3 p = f.start;
    for (int k = 0; k < 400; ++k) {
      t += dt(rng);
      p += 0.3 * (f.slot - p).normalized() * dt(rng) + Vec3(u(rng), u(rng), 0.0) * 0.01;
      f.samples.push_back({t, p, share(rng) < 0.5 ? 0.0 : share(rng)});
    }
    const double wait = t + 0.01 - 5.0;
    const WaitParts parts = break_down_wait(5.0, wait, f, model);
    ASSERT_NEAR(parts.sum(), wait, 1e-9) << "seed " << seed;
    ASSERT_TRUE(std::isfinite(parts.remainder)) << "seed " << seed;
  }
}

// On a real mission: every served event is broken down, the means sum to the mean waiting time, a lone
// UAV in an empty domain loses nothing to avoidance, and recording the flights changes no result.
TEST(WaitBreakdown, OnAMissionThePartsSumAndRecordingChangesNothing) {
  const std::string text = R"(version: 1
name: breakdown
domain: {bounds: [[0, 8], [0, 8]], cells: [40, 40]}
demand:
  - {uavs: 1, rate: 0.01, density: uniform}
  - {uavs: 2, rate: 0.01, density: uniform}
fleet:
  vehicles:
    - {id: a, start: [1, 1]}
    - {id: b, start: [7, 1]}
    - {id: c, start: [4, 7]}
events:
  scripted:
    - {time: 8.0, position: [6.5, 6.5], uavs: 1}
    - {time: 20.0, position: [2.0, 4.0], uavs: 2}
duration: 40
)";
  const Scenario sc = parse_scenario(text, "breakdown.yaml", ".");
  MissionOptions on;
  on.record_flights = true;
  MissionOptions off;
  Mission with(sc, on), without(sc, off);
  while (!with.finished()) with.advance(1.0);
  while (!without.finished()) without.advance(1.0);
  EXPECT_EQ(with.metrics().mean_waiting_time, without.metrics().mean_waiting_time);
  EXPECT_EQ(with.metrics().min_separation, without.metrics().min_separation);
  EXPECT_TRUE(without.flights().empty());
  const WaitBreakdown b = with.wait_breakdown();
  ASSERT_EQ(with.metrics().served, 2);
  EXPECT_EQ(b.events, 2);
  EXPECT_EQ(b.missing, 0);
  EXPECT_NEAR(b.mean_waiting_time, with.metrics().mean_waiting_time, 1e-12);
  EXPECT_NEAR(b.mean.sum(), b.mean_waiting_time, 1e-9);
  EXPECT_GT(b.mean.straight, 0.5);
  // The lone UAV's event alone.
  const auto events = with.events();
  const std::vector<EventWait> first{{events[0].id, events[0].time, events[0].waiting_time}};
  const WaitBreakdown lone = break_down_waits(first, with.flights(), with.wait_model());
  ASSERT_EQ(lone.events, 1);
  EXPECT_EQ(lone.mean.avoidance, 0.0);
  EXPECT_LT(std::abs(lone.mean.final_approach), 0.2);
  EXPECT_LT(std::abs(lone.mean.remainder), 0.5);
  EXPECT_NEAR(lone.mean.sum(), *events[0].waiting_time, 1e-9);
}

TEST(FlightLog, KeepsOnlyOpenFlightsAndTheFilterSharePerSample) {
  FlightLog log(2);
  log.control_tick(0, true);  // no flight open: nothing kept
  log.sample(0, 0.02, Vec3::Zero());
  log.dispatched(0, 7, 0.1, Vec3(1, 0, 1), Vec3(3, 0, 1), {Vec3(1, 0, 1), Vec3(3, 0, 1)});
  log.control_tick(0, true);
  log.control_tick(0, false);
  log.sample(0, 0.12, Vec3(1.1, 0, 1));
  log.control_tick(0, false);
  log.control_tick(0, false);
  log.sample(0, 0.14, Vec3(1.2, 0, 1));
  log.sample(1, 0.14, Vec3(5, 5, 1));  // vehicle 1 flies no flight
  log.arrived(0, 0.15);
  log.sample(0, 0.16, Vec3(1.3, 0, 1));  // after the arrival: not kept
  log.dispatched(1, 8, 0.2, Vec3(5, 5, 1), Vec3(6, 5, 1), {});
  log.cancelled(1);
  log.arrived(1, 0.3);  // cut short: no arrival
  ASSERT_EQ(log.flights().size(), 2u);
  const Flight& f = log.flights()[0];
  EXPECT_EQ(f.event, 7);
  ASSERT_EQ(f.samples.size(), 2u);
  EXPECT_DOUBLE_EQ(f.samples[0].filtered, 0.5);
  EXPECT_DOUBLE_EQ(f.samples[1].filtered, 0.0);
  ASSERT_TRUE(f.arrived.has_value());
  EXPECT_DOUBLE_EQ(*f.arrived, 0.15);
  EXPECT_FALSE(log.flights()[1].arrived.has_value());
  EXPECT_TRUE(log.flights()[1].samples.empty());
}
